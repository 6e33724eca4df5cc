#include "metrics/polyline_ops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mapunc::metrics {
namespace {

// The vertices walked in order, the first repeated at the end when closed.
Points2 Walk(const Points2& points, bool closed) {
  Points2 walk = points;
  if (closed && points.size() >= 2) walk.push_back(points.front());
  return walk;
}

std::vector<double> CumulativeLengths(const Points2& walk) {
  std::vector<double> cum(walk.size(), 0.0);
  for (size_t i = 1; i < walk.size(); ++i) cum[i] = cum[i - 1] + (walk[i] - walk[i - 1]).norm();
  return cum;
}

Eigen::Vector2d Interpolate(const Points2& walk, const std::vector<double>& cum, double s) {
  if (s <= 0.0) return walk.front();
  if (s >= cum.back()) return walk.back();
  const size_t hi = std::upper_bound(cum.begin(), cum.end(), s) - cum.begin();
  const size_t lo = hi - 1;
  const double seg = cum[hi] - cum[lo];
  const double t = seg > 0.0 ? (s - cum[lo]) / seg : 0.0;
  return walk[lo] + t * (walk[hi] - walk[lo]);
}

// Segments intersect (proper or touching) — orientation test.
bool SegmentsCross(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                   const Eigen::Vector2d& q2) {
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  const double d1 = cross(q1, q2, p1), d2 = cross(q1, q2, p2);
  const double d3 = cross(p1, p2, q1), d4 = cross(p1, p2, q2);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

}  // namespace

Points2 ResampleEvenly(const Points2& points, int n, bool closed) {
  Points2 out;
  if (points.empty() || n <= 0) return out;
  const Points2 walk = Walk(points, closed);
  const std::vector<double> cum = CumulativeLengths(walk);
  const double length = cum.back();
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double s = n == 1 ? 0.0 : length * i / (n - 1);
    out.push_back(length > 0.0 ? Interpolate(walk, cum, s) : points.front());
  }
  return out;
}

Eigen::Vector2d PointAtArcLength(const Points2& points, bool closed, double s) {
  const Points2 walk = Walk(points, closed);
  const std::vector<double> cum = CumulativeLengths(walk);
  const double length = cum.back();
  if (length <= 0.0) return points.front();
  if (closed) {
    s = std::fmod(s, length);
    if (s < 0.0) s += length;
  }
  return Interpolate(walk, cum, s);
}

double ArcLengthOfNearest(const Points2& points, bool closed, const Eigen::Vector2d& p) {
  const Points2 walk = Walk(points, closed);
  const std::vector<double> cum = CumulativeLengths(walk);
  double best_d = std::numeric_limits<double>::infinity(), best_s = 0.0;
  if (walk.size() == 1) return 0.0;
  for (size_t i = 0; i + 1 < walk.size(); ++i) {
    const Eigen::Vector2d ab = walk[i + 1] - walk[i];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - walk[i]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (walk[i] + t * ab - p).norm();
    if (d < best_d) {
      best_d = d;
      best_s = cum[i] + t * std::sqrt(len2);
    }
  }
  return best_s;
}

double PolylineDistance(const Points2& a, const Points2& b) {
  if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  // Point-to-segment in both directions is the exact segment distance unless segments cross.
  auto one_way = [&best](const Points2& from, const Points2& to) {
    for (const auto& p : from) {
      if (to.size() == 1) {
        best = std::min(best, (p - to[0]).norm());
        continue;
      }
      for (size_t j = 0; j + 1 < to.size(); ++j)
        best = std::min(best, PointToSegmentDistance(p, to[j], to[j + 1]));
    }
  };
  one_way(a, b);
  one_way(b, a);
  if (best == 0.0) return 0.0;
  for (size_t i = 0; i + 1 < a.size(); ++i)
    for (size_t j = 0; j + 1 < b.size(); ++j)
      if (SegmentsCross(a[i], a[i + 1], b[j], b[j + 1])) return 0.0;
  return best;
}

bool PolylinesWithin(const Points2& a, const Points2& b, double limit) {
  if (a.empty() || b.empty()) return false;
  Eigen::Vector2d amin = a[0], amax = a[0], bmin = b[0], bmax = b[0];
  for (const auto& p : a) amin = amin.cwiseMin(p), amax = amax.cwiseMax(p);
  for (const auto& p : b) bmin = bmin.cwiseMin(p), bmax = bmax.cwiseMax(p);
  const Eigen::Vector2d gap = (bmin - amax).cwiseMax(amin - bmax).cwiseMax(0.0);
  if (gap.norm() > limit) return false;
  return PolylineDistance(a, b) <= limit;
}

}  // namespace mapunc::metrics
