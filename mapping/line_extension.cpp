#include "mapping/line_extension.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::mapping {
double DistanceToEdge(const Eigen::Vector2d& p, const Eigen::Vector2d& d, const BevGrid& g) {
  const double hx = g.range_x_m / 2.0, hy = g.range_y_m / 2.0;
  double best = 1e9;
  if (d.x() > 1e-9) best = std::min(best, (hx - p.x()) / d.x());
  if (d.x() < -1e-9) best = std::min(best, (-hx - p.x()) / d.x());
  if (d.y() > 1e-9) best = std::min(best, (hy - p.y()) / d.y());
  if (d.y() < -1e-9) best = std::min(best, (-hy - p.y()) / d.y());
  return std::max(0.0, best);
}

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

void ContinueStraight(RawElement* e, bool at_end, const Eigen::Vector2d& d, double length_m) {
  const Eigen::Vector2d tip = at_end ? e->line.back() : e->line.front();
  const double base = at_end ? e->gap_m.back() : e->gap_m.front();
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> gaps;
  for (double s = 0.5; s < length_m; s += 0.5) pts.push_back(tip + s * d), gaps.push_back(base + s);
  pts.push_back(tip + length_m * d), gaps.push_back(base + length_m);
  if (at_end) {
    e->line.insert(e->line.end(), pts.begin(), pts.end());
    e->gap_m.insert(e->gap_m.end(), gaps.begin(), gaps.end());
    e->extrap_end_m += length_m;
  } else {
    std::reverse(pts.begin(), pts.end());
    std::reverse(gaps.begin(), gaps.end());
    e->line.insert(e->line.begin(), pts.begin(), pts.end());
    e->gap_m.insert(e->gap_m.begin(), gaps.begin(), gaps.end());
    e->extrap_start_m += length_m;
  }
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
    ContinueStraight(e, at_end, d, to_edge);
    kind = EndKind::kExtended;
  }
}

void EndAtRangeInset(RawElement* e, const BevGrid& grid, double inset_m) {
  if (e->closed || e->line.size() < 2) return;
  BevGrid inner = grid;
  inner.range_x_m -= 2.0 * inset_m;
  inner.range_y_m -= 2.0 * inset_m;
  const double hx = inner.range_x_m / 2.0, hy = inner.range_y_m / 2.0;
  auto inside = [&](const Eigen::Vector2d& p) {
    return std::abs(p.x()) <= hx && std::abs(p.y()) <= hy;
  };
  for (bool at_end : {false, true}) {
    const EndKind kind = at_end ? e->end : e->start;
    if (kind != EndKind::kRangeEdge && kind != EndKind::kExtended) continue;
    if (!at_end) ReverseElement(e);
    std::vector<Eigen::Vector2d>& l = e->line;
    std::vector<double>& gaps = e->gap_m;
    if (inside(l.back())) {
      const Eigen::Vector2d d = OutwardDirection(l, true, 4.0);
      const double ahead = d.isZero() ? 0.0 : DistanceToEdge(l.back(), d, inner);
      if (ahead > 1e-3) ContinueStraight(e, true, d, ahead);
    } else {
      // Trim back to the last point inside, plus where the line leaves it.
      size_t k = l.size() - 1;
      while (k > 0 && !inside(l[k - 1])) --k;
      if (k > 0) {
        const Eigen::Vector2d a = l[k - 1], b = l[k];
        // Where a -> b (a inside, b outside) leaves the inner box.
        double lo = 1.0;
        for (int axis : {0, 1}) {
          const double h = axis == 0 ? hx : hy;
          if (std::abs(b[axis]) > h)
            lo = std::min(lo, (std::copysign(h, b[axis]) - a[axis]) / (b[axis] - a[axis]));
        }
        const double g = gaps[k - 1] + lo * (gaps[k] - gaps[k - 1]);
        double trimmed = (1.0 - lo) * (b - a).norm();
        for (size_t j = k + 1; j < l.size(); ++j) trimmed += (l[j] - l[j - 1]).norm();
        e->extrap_end_m = std::max(0.0, e->extrap_end_m - trimmed);
        l.resize(k);
        gaps.resize(k);
        l.push_back(a + lo * (b - a));
        gaps.push_back(g);
      }
    }
    if (!at_end) ReverseElement(e);
  }
}

}  // namespace mapunc::mapping
