#include "mapping/dash_splits.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::mapping {

bool DashSplits(const std::vector<const Piece*>& chain, const RawElement& line,
                const cv::Mat& observed, const BevGrid& grid, const DashPatternOptions& pattern,
                DashedLine* out) {
  if (chain.size() < 3 || line.line.size() < 2) return false;
  Eigen::Vector2d o = line.line.front();
  Eigen::Vector2d u = (line.line.back() - o).normalized();
  if (u.x() < 0) o = line.line.back(), u = -u;
  auto cut_short = [&](const Eigen::Vector2d& p) {  // beyond a dash end: unseen or outside
    const Eigen::Vector2d g = grid.ToGrid(p);
    const int r = static_cast<int>(g.x()), c = static_cast<int>(g.y());
    if (r < 0 || c < 0 || r >= grid.rows || c >= grid.cols) return true;
    return observed.at<uint8_t>(r, c) == 0;
  };
  struct Dash {
    double a, b;
    bool clipped;
  };
  std::vector<Dash> d;
  for (const Piece* p : chain) {
    const Eigen::Vector2d e0 = p->centre + p->tmin * p->u, e1 = p->centre + p->tmax * p->u;
    double a = (e0 - o).dot(u), b = (e1 - o).dot(u);
    if (a > b) std::swap(a, b);
    const bool clipped = cut_short(o + (a - 0.6) * u) || cut_short(o + (b + 0.6) * u);
    d.push_back({a, b + grid.cell_m, clipped});
  }
  std::sort(d.begin(), d.end(), [](const Dash& x, const Dash& y) { return x.a < y.a; });
  std::vector<double> lens, gaps;
  for (size_t i = 0; i < d.size(); ++i) {
    if (!d[i].clipped) lens.push_back(d[i].b - d[i].a);
    if (i + 1 < d.size() && !d[i].clipped && !d[i + 1].clipped) gaps.push_back(d[i + 1].a - d[i].b);
  }
  if (lens.size() < 2 || gaps.size() < 1) return false;
  const double dash = Median(lens), gap = Median(gaps);
  if (dash < pattern.min_dash_m || dash > pattern.max_dash_m || gap < pattern.min_gap_m ||
      gap > pattern.max_gap_m)
    return false;  // not a dash pattern
  int regular = 0;
  for (double l : lens) regular += std::abs(l - dash) < pattern.regular_m;
  if (regular < 2) return false;
  out->lo = (o + d.front().a * u).x();
  out->hi = (o + d.back().b * u).x();
  out->lateral = o.y() + (0.0 - o.x()) * (std::abs(u.x()) > 1e-6 ? u.y() / u.x() : 0.0);
  auto add = [&](double against, double along) {
    out->candidates.push_back({o + against * u, o + along * u, u, out->lateral});
  };
  for (size_t i = 0; i < d.size(); ++i) {
    if (d[i].clipped) continue;
    const double len = d[i].b - d[i].a;
    // Pattern running against +x: the piece boundary is where its first dash
    // ends (a + dash), at a truncated dash's near end, or right after a dash
    // followed by a short gap; running along +x, mirrored.
    if (len > dash + pattern.irregular_m)
      add(d[i].a + dash, d[i].b - dash);
    else if (len < dash - pattern.irregular_m)
      add(d[i].a, d[i].b);
    if (i + 1 < d.size() && !d[i + 1].clipped && d[i + 1].a - d[i].b < gap - pattern.short_gap_m)
      add(d[i].b, d[i + 1].a);
  }
  return true;
}

std::vector<RoadCut> ChooseSplits(const std::vector<DashedLine>& lines, double centre_lateral) {
  std::vector<SplitCandidate> picks;
  for (const auto& l : lines)
    for (auto c : l.candidates) {
      c.h1 = c.lateral > centre_lateral ? c.h1 : c.h2;
      picks.push_back(c);
    }
  std::vector<RoadCut> found;
  for (size_t i = 0; i < picks.size(); ++i) {
    const SplitCandidate& k = picks[i];
    int agree = 0, covering = 0;
    for (size_t j = 0; j < picks.size(); ++j)
      if (j != i && std::abs(picks[j].lateral - k.lateral) > 1.0 &&
          std::abs((picks[j].h1 - k.h1).dot(k.u)) < 1.0)
        ++agree;
    for (const auto& l : lines) covering += k.h1.x() > l.lo + 1.0 && k.h1.x() < l.hi - 1.0;
    found.push_back({k.h1, k.u, agree > 0 || covering <= 1});
  }
  std::stable_partition(found.begin(), found.end(),
                        [](const RoadCut& c) { return c.corroborated; });
  std::vector<RoadCut> cuts;
  for (const RoadCut& k : found) {
    bool merged = false;
    for (const auto& m : cuts) merged |= std::abs((m.point - k.point).dot(m.dir)) < 2.5;
    if (!merged) cuts.push_back(k);
  }
  return cuts;
}

std::vector<RawElement> CutAtSplits(std::vector<RawElement> lines, const std::vector<RoadCut>& cuts,
                                    double max_angle_rad) {
  for (const auto& cut : cuts) {
    std::vector<RawElement> next;
    for (auto& e : lines) {
      const Eigen::Vector2d dir = (e.line.back() - e.line.front());
      if (dir.norm() < 1e-6 || std::abs(dir.normalized().dot(cut.dir)) < std::cos(max_angle_rad)) {
        next.push_back(std::move(e));
        continue;
      }
      size_t k = 1;
      bool found = false;
      for (; k < e.line.size(); ++k) {
        const double s0 = (e.line[k - 1] - cut.point).dot(cut.dir),
                     s1 = (e.line[k] - cut.point).dot(cut.dir);
        if ((s0 < 0) != (s1 < 0)) {
          found = true;
          break;
        }
      }
      const Eigen::Vector2d n(-cut.dir.y(), cut.dir.x());
      if (!found || std::abs((e.line[k - 1] - cut.point).dot(n)) > 25.0) {
        next.push_back(std::move(e));
        continue;
      }
      const double s0 = (e.line[k - 1] - cut.point).dot(cut.dir),
                   s1 = (e.line[k] - cut.point).dot(cut.dir);
      const double f = s0 / (s0 - s1);
      const Eigen::Vector2d p = e.line[k - 1] + f * (e.line[k] - e.line[k - 1]);
      const double g = e.gap_m[k - 1] + f * (e.gap_m[k] - e.gap_m[k - 1]);
      RawElement a = e, b = e;
      a.line.assign(e.line.begin(), e.line.begin() + k);
      a.gap_m.assign(e.gap_m.begin(), e.gap_m.begin() + k);
      a.line.push_back(p), a.gap_m.push_back(g);
      a.end = EndKind::kEvidence;
      a.extrap_end_m = 0.0;
      b.line.assign(e.line.begin() + k, e.line.end());
      b.gap_m.assign(e.gap_m.begin() + k, e.gap_m.end());
      b.line.insert(b.line.begin(), p), b.gap_m.insert(b.gap_m.begin(), g);
      b.start = EndKind::kEvidence;
      b.extrap_start_m = 0.0;
      for (RawElement* part : {&a, &b})
        if (PolylineLength(part->line, false) >= 1.5) next.push_back(std::move(*part));
    }
    lines = std::move(next);
  }
  return lines;
}
}  // namespace mapunc::mapping
