#include "mapping/kerb_lines.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::mapping {
namespace {

Eigen::Vector2d TangentAt(const std::vector<Eigen::Vector2d>& l, size_t i) {
  const size_t a = i == 0 ? 0 : i - 1, b = std::min(l.size() - 1, i + 1);
  const Eigen::Vector2d d = l[b] - l[a];
  return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
}

double MinSquaredDistance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  double best = 1e18;
  for (const auto& q : line) best = std::min(best, (p - q).squaredNorm());
  return best;
}

}  // namespace

LineSides ClassifySides(const std::vector<Eigen::Vector2d>& line, const cv::Mat& background,
                        const cv::Mat& observed, double asphalt, double threshold,
                        const BevGrid& grid) {
  LineSides s;
  int off_l = 0, off_r = 0;
  // Beyond the blur of a 0.25-0.3 m line and inside one lane width.
  static constexpr double kOffsets[] = {0.7, 1.0, 1.4};
  for (size_t i = 0; i < line.size(); ++i) {
    const Eigen::Vector2d t = TangentAt(line, i);
    const Eigen::Vector2d n(-t.y(), t.x());  // left of the direction of travel along the line
    for (int side : {+1, -1}) {
      for (double d : kOffsets) {
        const Eigen::Vector2d g = grid.ToGrid(line[i] + side * d * n);
        const int r = static_cast<int>(g.x()), c = static_cast<int>(g.y());
        if (r < 0 || c < 0 || r >= grid.rows || c >= grid.cols) continue;
        if (!observed.at<uint8_t>(r, c)) continue;
        const bool off = std::abs(background.at<uint8_t>(r, c) - asphalt) > threshold;
        if (side > 0)
          ++s.samples_left, off_l += off;
        else
          ++s.samples_right, off_r += off;
      }
    }
  }
  s.off_left = s.samples_left ? static_cast<double>(off_l) / s.samples_left : 0.0;
  s.off_right = s.samples_right ? static_cast<double>(off_r) / s.samples_right : 0.0;
  return s;
}

std::vector<RawElement> TakeKerbs(std::vector<RawElement>* dividers, const cv::Mat& background,
                                  const cv::Mat& observed, double asphalt, double threshold,
                                  const BevGrid& grid, double half_width_m) {
  std::vector<RawElement> kerbs, keep;
  for (auto& e : *dividers) {
    const LineSides s = ClassifySides(e.line, background, observed, asphalt, threshold, grid);
    const int min_samples = 6;
    // Mostly off-road on one side, mostly road on the other: a kerb. (A
    // divider has road on both sides; a line with neither side road, e.g.
    // inside the smear of a car, is left as it is.)
    int road_side = 0;
    if (s.samples_left >= min_samples && s.samples_right >= min_samples) {
      // The road side may show some off-road samples (a car parked at the kerb, its
      // smear; docs/mapper.md says how the shares were chosen).
      if (s.off_left > 0.6 && s.off_right < 0.35) road_side = -1;
      if (s.off_right > 0.6 && s.off_left < 0.35) road_side = +1;
    }
    if (road_side == 0) {
      keep.push_back(std::move(e));
      continue;
    }
    RawElement k = std::move(e);
    k.cls = MapClass::kBoundary;
    std::vector<Eigen::Vector2d> shifted(k.line.size());
    for (size_t i = 0; i < k.line.size(); ++i) {
      const Eigen::Vector2d t = TangentAt(k.line, i);
      shifted[i] = k.line[i] + road_side * half_width_m * Eigen::Vector2d(-t.y(), t.x());
    }
    k.line = std::move(shifted);
    // A kerb stone fading out of sight is no end of the road edge.
    if (k.start == EndKind::kVisible) k.start = EndKind::kEvidence;
    if (k.end == EndKind::kVisible) k.end = EndKind::kEvidence;
    kerbs.push_back(std::move(k));
  }
  *dividers = std::move(keep);
  return kerbs;
}

std::vector<RawElement> TrimAlongKerbs(const std::vector<RawElement>& region,
                                       const std::vector<RawElement>& kerbs, double distance_m,
                                       double min_length_m) {
  if (kerbs.empty()) return region;
  std::vector<RawElement> out;
  const double d2 = distance_m * distance_m;
  for (const auto& e : region) {
    std::vector<char> along(e.line.size(), 0);
    for (size_t i = 0; i < e.line.size(); ++i)
      for (const auto& k : kerbs)
        if (MinSquaredDistance(e.line[i], k.line) < d2) along[i] = 1;
    SplitWhereMarked(e, along, EndKind::kEvidence, min_length_m, &out);
  }
  return out;
}

}  // namespace mapunc::mapping
