// Polyline basics every library shares (2D points in any one frame).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace mapunc {

/// Total length; a closed polyline includes the segment from the last point back to the first.
inline double PolylineLength(const std::vector<Eigen::Vector2d>& line, bool closed = false) {
  double length = 0.0;
  for (size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
  if (closed && line.size() > 1) length += (line.front() - line.back()).norm();
  return length;
}

/// Distance from `p` to the segment [a, b] (to `a` when the segment has no length).
inline double PointToSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                     const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace mapunc
