// Polygon union that does not lose area. Boost.Geometry's union (1.74, as in
// Debian 12) can return less area than its larger input, or self-intersecting
// rings that make every later union lose more, when edges of its inputs are
// nearly collinear: the shared edges of adjoining lanes and road segments
// once rotated into the ego frame (one ulp of yaw changed the result).
#pragma once

// With bg::buffer, GCC 12 reports -Wmaybe-uninitialized inside Boost 1.74's
// envelope code (boost/geometry/algorithms/detail/expand/indexed.hpp); it is
// reported at those header lines, so it is silenced for them here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace mapunc::drive {

using BPoint = boost::geometry::model::d2::point_xy<double>;
using BPolygon = boost::geometry::model::polygon<BPoint>;  // clockwise exterior, closed rings
using BMultiPolygon = boost::geometry::model::multi_polygon<BPolygon>;

/// The union of a and b, checked: at least the larger input's area and valid.
/// A union that fails is redone with both inputs grown by 1 mm (mitred) and
/// the result shrunk back by 1 mm (vertices move by micrometres), then on
/// coordinates snapped to a 1 mm grid; if both fail, the larger input is
/// returned and a warning logged, rather than area dropped silently.
BMultiPolygon UniteChecked(const BMultiPolygon& a, const BMultiPolygon& b);

}  // namespace mapunc::drive
