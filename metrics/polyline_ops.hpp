// Polyline helpers the metrics share: even resampling along arc length and
// point/segment distances. Points are 2D, in whatever frame the caller uses.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/polyline.hpp"

namespace mapunc::metrics {

using Points2 = std::vector<Eigen::Vector2d>;

using mapunc::PointToSegmentDistance;
using mapunc::PolylineLength;

/// `n` points evenly spaced by arc length from the first point to the end, both ends included
/// (MapTR's resampling: a closed ring is walked once, so its last sample repeats the first).
/// Fewer than two input points, or zero length, give `n` copies of the first point.
Points2 ResampleEvenly(const Points2& points, int n, bool closed);

/// The point at arc length `s` along the polyline (clamped to [0, length] when open, taken
/// modulo the perimeter when closed).
Eigen::Vector2d PointAtArcLength(const Points2& points, bool closed, double s);

/// Arc length of the point of the polyline nearest to `p`.
double ArcLengthOfNearest(const Points2& points, bool closed, const Eigen::Vector2d& p);

/// Smallest distance between two polylines (0 when they cross). Open polylines only;
/// pass a closed ring with its first point repeated at the end.
double PolylineDistance(const Points2& a, const Points2& b);

/// PolylineDistance(a, b) <= limit, with a bounding-box shortcut.
bool PolylinesWithin(const Points2& a, const Points2& b, double limit);

}  // namespace mapunc::metrics
