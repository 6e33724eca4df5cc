#include "mapping/boundary_detection.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mapping/marking_pieces.hpp"

namespace mapunc::mapping {
namespace {

Eigen::Vector2d EndTangent(const std::vector<Eigen::Vector2d>& l, bool at_end) {
  const size_t n = l.size();
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  if (at_end) {
    size_t k = n - 1;
    while (k > 0 && (l[n - 1] - l[k]).norm() < 2.0) --k;
    d = l[n - 1] - l[k];
  } else {
    size_t k = 0;
    while (k + 1 < n && (l[k] - l[0]).norm() < 2.0) ++k;
    d = l[0] - l[k];
  }
  return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
}

}  // namespace

void JoinEvidence(const RawElement& a, const RawElement& b, RawElement* joined) {
  const double la = PolylineLength(a.line, false), lb = PolylineLength(b.line, false);
  const double total = std::max(1e-6, la + lb);
  joined->spread_m = (a.spread_m * la + b.spread_m * lb) / total;
  joined->quality = std::max(a.quality, b.quality);
  joined->contrast = std::max(a.contrast, b.contrast);
  joined->snr = std::max(a.snr, b.snr);
  joined->edge_step =
      a.edge_step > 0.0 && b.edge_step > 0.0 ? (a.edge_step * la + b.edge_step * lb) / total : 0.0;
}

double EdgeStep(const std::vector<Eigen::Vector2d>& line, const cv::Mat& background,
                const cv::Mat& observed, const BevGrid& grid, double side_m) {
  std::vector<double> steps;
  for (size_t i = 0; i < line.size(); ++i) {
    const size_t a = i == 0 ? 0 : i - 1, b = std::min(line.size() - 1, i + 1);
    const Eigen::Vector2d d = line[b] - line[a];
    if (d.norm() < 1e-9) continue;
    const Eigen::Vector2d n(-d.y() / d.norm(), d.x() / d.norm());
    int level[2];
    bool ok = true;
    for (int k = 0; k < 2 && ok; ++k) {
      const Eigen::Vector2d g = grid.ToGrid(line[i] + (k ? -side_m : side_m) * n);
      const int r = static_cast<int>(g.x()), c = static_cast<int>(g.y());
      ok = r >= 0 && c >= 0 && r < grid.rows && c < grid.cols && observed.at<uint8_t>(r, c);
      if (ok) level[k] = background.at<uint8_t>(r, c);
    }
    if (ok) steps.push_back(std::abs(level[0] - level[1]));
  }
  return Median(steps);
}

std::vector<RawElement> JoinCollinear(std::vector<RawElement> lines, double max_gap,
                                      double max_lateral, double max_angle_rad) {
  const double cos_max = std::cos(max_angle_rad);
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < lines.size() && !merged; ++i) {
      for (size_t j = 0; j < lines.size() && !merged; ++j) {
        if (i == j || lines[i].closed || lines[j].closed) continue;
        for (int flip = 0; flip < 4 && !merged; ++flip) {
          RawElement a = lines[i], b = lines[j];
          if (flip & 1) ReverseElement(&a);
          if (flip & 2) ReverseElement(&b);
          const Eigen::Vector2d pa = a.line.back(), pb = b.line.front();
          const Eigen::Vector2d ta = EndTangent(a.line, true), tb = -EndTangent(b.line, false);
          const Eigen::Vector2d gap = pb - pa;
          const double d = gap.norm();
          if (d > max_gap || ta.dot(tb) < cos_max) continue;
          if (d > 1.0 && gap.normalized().dot(ta) < cos_max) continue;
          if (std::abs(gap.dot(Eigen::Vector2d(-ta.y(), ta.x()))) > max_lateral + 0.1 * d) continue;
          RawElement m = a;
          for (double s = 0.5; s < d; s += 0.5) {
            m.line.push_back(pa + gap * (s / d));
            m.gap_m.push_back(std::min(s, d - s));
          }
          m.line.insert(m.line.end(), b.line.begin(), b.line.end());
          m.gap_m.insert(m.gap_m.end(), b.gap_m.begin(), b.gap_m.end());
          m.end = b.end;
          m.extrap_end_m = b.extrap_end_m;
          JoinEvidence(a, b, &m);
          lines[i] = std::move(m);
          lines.erase(lines.begin() + j);
          merged = true;
        }
      }
    }
  }
  return lines;
}

std::vector<RawElement> FindBoundaries(const cv::Mat& background, const cv::Mat& observed,
                                       double asphalt, double threshold, const BevGrid& grid,
                                       const ExtractionOptions& o) {
  std::vector<RawElement> out;
  cv::Mat diff;
  cv::absdiff(background, cv::Scalar(asphalt), diff);
  cv::Mat road = diff <= threshold;
  const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
  cv::morphologyEx(road, road, cv::MORPH_CLOSE, k5);
  cv::morphologyEx(road, road, cv::MORPH_OPEN, k5);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(road, labels, stats, centroids, 8, CV_32S);
  if (n <= 1) return out;
  // The road component: the largest one reaching the ego's surroundings.
  const Eigen::Vector2d lo = grid.ToGrid({8.0, 3.0}), hi = grid.ToGrid({-8.0, -3.0});
  std::vector<int> count(n, 0);
  for (int r = std::max(0, static_cast<int>(lo.x()));
       r < std::min(grid.rows, static_cast<int>(hi.x())); ++r)
    for (int c = std::max(0, static_cast<int>(lo.y()));
         c < std::min(grid.cols, static_cast<int>(hi.y())); ++c)
      ++count[labels.at<int>(r, c)];
  int best = -1;
  for (int i = 1; i < n; ++i)
    if (count[i] > 0 &&
        (best < 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)))
      best = i;
  if (best < 0) return out;
  cv::Mat comp = labels == best;
  // Cells near unobserved ground or the grid border carry no boundary evidence.
  cv::Mat unseen = observed == 0;
  cv::dilate(unseen, unseen, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(comp, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  const double min_hole_cells = 12.0 / (grid.cell_m * grid.cell_m);
  for (size_t ci = 0; ci < contours.size(); ++ci) {
    const auto& ct = contours[ci];
    const bool hole = hierarchy[ci][3] >= 0;
    if (hole && std::abs(cv::contourArea(ct)) < min_hole_cells) continue;
    const int m = static_cast<int>(ct.size());
    if (m < 8) continue;
    std::vector<char> valid(m);
    std::vector<char> at_border(m);
    for (int i = 0; i < m; ++i) {
      const cv::Point& p = ct[i];
      at_border[i] = p.x <= 1 || p.y <= 1 || p.x >= grid.cols - 2 || p.y >= grid.rows - 2;
      valid[i] = !at_border[i] && !unseen.at<uint8_t>(p.y, p.x);
    }
    int start = 0;
    while (start < m && valid[start]) ++start;
    const bool all_valid = start == m;
    if (all_valid) start = 0;
    // Walk once around the ring from an invalid point, cutting runs of valid ones.
    std::vector<std::vector<int>> runs;
    std::vector<int> cur;
    for (int k = 0; k <= m; ++k) {
      const int i = (start + k) % m;
      if (k < m && valid[i]) {
        cur.push_back(i);
      } else if (!cur.empty()) {
        runs.push_back(cur);
        cur.clear();
      }
    }
    for (const auto& run : runs) {
      const int len = static_cast<int>(run.size());
      if (len * grid.cell_m < o.min_boundary_length_m) continue;
      std::vector<Eigen::Vector2d> raw(len);
      for (int k = 0; k < len; ++k) {
        const cv::Point& p = ct[run[k]];
        raw[k] = grid.FromGrid(p.y + 0.5, p.x + 0.5);
      }
      // Moving average over ~1 m smooths the cell staircase.
      const int h = std::max(1, static_cast<int>(std::lround(0.5 / grid.cell_m)));
      std::vector<Eigen::Vector2d> smooth(len);
      for (int k = 0; k < len; ++k) {
        Eigen::Vector2d s = Eigen::Vector2d::Zero();
        int cnt = 0;
        for (int j = std::max(0, k - h); j <= std::min(len - 1, k + h); ++j) s += raw[j], ++cnt;
        smooth[k] = s / cnt;
      }
      // Cut at sharp turns: a kerb turns gently; the outline of a parked car,
      // a pedestrian or an occluded patch turns sharply. The smooth pieces
      // are joined again across such excursions below.
      const int w = std::max(2, static_cast<int>(std::lround(0.9 / grid.cell_m)));
      std::vector<int> breaks;
      for (int k = w; k + w < len; ++k) {
        const Eigen::Vector2d d0 = smooth[k] - smooth[k - w], d1 = smooth[k + w] - smooth[k];
        if (d0.norm() < 1e-6 || d1.norm() < 1e-6) continue;
        if (d0.normalized().dot(d1.normalized()) <
            std::cos(o.angle_gates.boundary_turn_deg * kPi / 180.0))
          breaks.push_back(k);
      }
      std::vector<std::pair<int, int>> parts;  // [k0, k1)
      int k0 = 0;
      for (size_t bi = 0; bi < breaks.size(); ++bi) {
        const int k = breaks[bi];
        if (k - w > k0) parts.push_back({k0, k - w});
        k0 = k + w;
      }
      if (len > k0) parts.push_back({k0, len});
      const int before = (run.front() - 1 + m) % m, after = (run.back() + 1) % m;
      for (const auto& [p0, p1] : parts) {
        if ((p1 - p0) * grid.cell_m < o.min_boundary_length_m) continue;
        RawElement e;
        e.cls = MapClass::kBoundary;
        double dev = 0;
        for (int k = p0; k < p1; ++k) dev += (raw[k] - smooth[k]).norm();
        e.spread_m = dev / (p1 - p0);
        const int step = std::max(1, h);
        for (int k = p0; k < p1; k += step) e.line.push_back(smooth[k]), e.gap_m.push_back(0.0);
        if ((e.line.back() - smooth[p1 - 1]).norm() > 1e-9)
          e.line.push_back(smooth[p1 - 1]), e.gap_m.push_back(0.0);
        e.start = p0 == 0 && at_border[before] ? EndKind::kRangeEdge : EndKind::kEvidence;
        e.end = p1 == len && at_border[after] ? EndKind::kRangeEdge : EndKind::kEvidence;
        // Boundary contrast: the background step across the edge.
        e.contrast = EdgeStep(e.line, background, observed, grid, kEdgeStepSideM);
        e.edge_step = threshold > 0.0 ? e.contrast / threshold : 0.0;
        // Kerbs run smooth and long; outlines of parked cars and shadows wiggle.
        const double chord = (smooth[p1 - 1] - smooth[p0]).norm();
        const double arc = std::max(1e-6, PolylineLength(e.line, false));
        const double straight = std::min(1.0, chord / arc);
        e.quality = std::min(1.0, arc / 15.0) * straight * straight;
        out.push_back(std::move(e));
      }
    }
  }
  return out;
}
}  // namespace mapunc::mapping
