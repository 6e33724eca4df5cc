#include "drive/polygon_union.hpp"

#include <algorithm>
#include <cmath>

#include "common/log.hpp"

namespace mapunc::drive {
namespace {

namespace bg = boost::geometry;
using BRing = BPolygon::ring_type;

// Snapping makes near-coincident vertices coincide.
BMultiPolygon SnappedToGrid(const BMultiPolygon& in, double grid_m) {
  BMultiPolygon out = in;
  for (BPolygon& poly : out) {
    auto snap = [grid_m](BRing& ring) {
      for (BPoint& p : ring)
        p = BPoint(std::round(p.x() / grid_m) * grid_m, std::round(p.y() / grid_m) * grid_m);
    };
    snap(poly.outer());
    for (BRing& h : poly.inners()) snap(h);
  }
  bg::correct(out);
  return out;
}

// Grown (or, negative, shrunk) by d with mitred corners: straight edges move by
// d, corners stay corners.
BMultiPolygon Offset(const BMultiPolygon& in, double d) {
  BMultiPolygon out;
  bg::buffer(in, out, bg::strategy::buffer::distance_symmetric<double>(d),
             bg::strategy::buffer::side_straight(), bg::strategy::buffer::join_miter(),
             bg::strategy::buffer::end_flat(), bg::strategy::buffer::point_square());
  return out;
}

}  // namespace

BMultiPolygon UniteChecked(const BMultiPolygon& a, const BMultiPolygon& b) {
  BMultiPolygon merged;
  const double floor_m2 = std::max(bg::area(a), bg::area(b)) - 1e-3;
  // An invalid result (self-intersecting rings) makes every later union with
  // it lose area, so validity is checked as well as the area.
  auto good = [&](double tolerance_m2) {
    return bg::area(merged) >= floor_m2 - tolerance_m2 && bg::is_valid(merged);
  };
  bg::union_(a, b, merged);
  if (good(0.0)) return merged;
  // Grown by a millimetre, the two overlap instead of meeting along nearly
  // collinear edges; the union is shrunk back by as much (vertices move by
  // micrometres). This repairs every union that failed on the default drive
  // (58 of 876 frames had one, which snapping alone did not fix).
  constexpr double kOverlapM = 1e-3;
  const double perimeter = bg::perimeter(a) + bg::perimeter(b);
  {
    BMultiPolygon grown;
    bg::union_(Offset(a, kOverlapM), Offset(b, kOverlapM), grown);
    merged = Offset(grown, -kOverlapM);
    if (good(kOverlapM * perimeter)) return merged;
  }
  merged.clear();
  bg::union_(SnappedToGrid(a, 1e-3), SnappedToGrid(b, 1e-3), merged);
  if (good(0.5e-3 * perimeter)) return merged;
  LOG_WARN("gt_map",
           "polygon union lost area or was invalid, also with the inputs grown by "
           "1 mm or snapped to a 1 mm grid; keeping the larger part");
  return bg::area(a) >= bg::area(b) ? a : b;
}

}  // namespace mapunc::drive
