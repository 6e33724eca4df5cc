#include "mapping/line_extension.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::mapping {
namespace {

// Unit direction out of the line at its end (at_end) or its start.
Eigen::Vector2d OutwardDirection(const std::vector<Eigen::Vector2d>& l, bool at_end,
                                 double tangent_m) {
  const size_t n = l.size();
  const Eigen::Vector2d& tip = at_end ? l[n - 1] : l[0];
  Eigen::Vector2d from = tip;
  for (size_t k = 1; k < n; ++k) {
    from = at_end ? l[n - 1 - k] : l[k];
    if ((tip - from).norm() >= tangent_m) break;
  }
  const Eigen::Vector2d d = tip - from;
  return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::Zero();
}

double DistanceToEdge(const Eigen::Vector2d& p, const Eigen::Vector2d& d, const BevGrid& g) {
  const double hx = g.range_x_m / 2.0, hy = g.range_y_m / 2.0;
  double best = 1e9;
  if (d.x() > 1e-9) best = std::min(best, (hx - p.x()) / d.x());
  if (d.x() < -1e-9) best = std::min(best, (-hx - p.x()) / d.x());
  if (d.y() > 1e-9) best = std::min(best, (hy - p.y()) / d.y());
  if (d.y() < -1e-9) best = std::min(best, (-hy - p.y()) / d.y());
  return std::max(0.0, best);
}

bool SegmentsCross(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                   const Eigen::Vector2d& q2) {
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  const double d1 = cross(q1, q2, p1), d2 = cross(q1, q2, p2);
  const double d3 = cross(p1, p2, q1), d4 = cross(p1, p2, q2);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

bool CrossesAny(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                const std::vector<RawElement>& lines) {
  for (const auto& l : lines)
    for (size_t j = 1; j < l.line.size(); ++j)
      if (SegmentsCross(a, b, l.line[j - 1], l.line[j])) return true;
  return false;
}

}  // namespace

bool ClipAtCrossings(RawElement* e, const std::vector<RawElement>& lines) {
  const size_t n = e->line.size();
  if (e->closed || n < 2 || lines.empty()) return true;
  std::vector<double> cum(n, 0.0);
  for (size_t i = 1; i < n; ++i) cum[i] = cum[i - 1] + (e->line[i] - e->line[i - 1]).norm();
  const double lo = e->extrap_start_m, hi = cum.back() - e->extrap_end_m;
  // Segments wholly on evidence.
  for (size_t i = 1; i < n; ++i)
    if (cum[i - 1] >= lo - 1e-6 && cum[i] <= hi + 1e-6 &&
        CrossesAny(e->line[i - 1], e->line[i], lines))
      return false;
  // Continued start: walk outwards from the evidence, stop before the first crossing.
  size_t first = 0;
  for (size_t i = n - 1; i > 0; --i) {
    if (cum[i] > lo + 1e-6) continue;
    if (CrossesAny(e->line[i - 1], e->line[i], lines)) {
      first = i;
      while (first < n - 1 && cum[first] < cum[i] + 1.0) ++first;
      break;
    }
  }
  size_t last = n - 1;
  for (size_t i = 1; i < n; ++i) {
    if (cum[i - 1] < hi - 1e-6) continue;
    if (CrossesAny(e->line[i - 1], e->line[i], lines)) {
      last = i - 1;
      while (last > 0 && cum[last] > cum[i - 1] - 1.0) --last;
      break;
    }
  }
  if (first >= last) return false;
  if (first > 0) {
    e->extrap_start_m = std::max(0.0, lo - cum[first]);
    e->start = EndKind::kEvidence;
  }
  if (last < n - 1) {
    e->extrap_end_m = std::max(0.0, cum[last] - hi);
    e->end = EndKind::kEvidence;
  }
  e->line = std::vector<Eigen::Vector2d>(e->line.begin() + first, e->line.begin() + last + 1);
  e->gap_m = std::vector<double>(e->gap_m.begin() + first, e->gap_m.begin() + last + 1);
  return e->line.size() >= 2;
}

void ExtendEndsToEdge(RawElement* e, const BevGrid& grid, double max_m, double tangent_m) {
  if (e->closed || e->line.size() < 2) return;
  for (bool at_end : {false, true}) {
    EndKind& kind = at_end ? e->end : e->start;
    if (kind != EndKind::kEvidence) continue;
    const Eigen::Vector2d d = OutwardDirection(e->line, at_end, tangent_m);
    if (d.isZero()) continue;
    const Eigen::Vector2d tip = at_end ? e->line.back() : e->line.front();
    const double to_edge = DistanceToEdge(tip, d, grid);
    if (to_edge > max_m || to_edge < 1e-3) continue;
    const double base = at_end ? e->gap_m.back() : e->gap_m.front();
    std::vector<Eigen::Vector2d> pts;
    std::vector<double> gaps;
    for (double s = 0.5; s < to_edge; s += 0.5)
      pts.push_back(tip + s * d), gaps.push_back(base + s);
    pts.push_back(tip + to_edge * d), gaps.push_back(base + to_edge);
    if (at_end) {
      e->line.insert(e->line.end(), pts.begin(), pts.end());
      e->gap_m.insert(e->gap_m.end(), gaps.begin(), gaps.end());
      e->extrap_end_m += to_edge;
    } else {
      std::reverse(pts.begin(), pts.end());
      std::reverse(gaps.begin(), gaps.end());
      e->line.insert(e->line.begin(), pts.begin(), pts.end());
      e->gap_m.insert(e->gap_m.begin(), gaps.begin(), gaps.end());
      e->extrap_start_m += to_edge;
    }
    kind = EndKind::kExtended;
  }
}

}  // namespace mapunc::mapping
