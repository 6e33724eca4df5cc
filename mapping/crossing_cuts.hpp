// Lines against zebra crossings. Lane paint stops at a zebra and starts again
// after it, and a kerb never runs along one; the extraction's dividers and
// boundaries are cut where they do anyway (continued through a car's smear,
// joined straight across the mouth of a side road, whose crossing lies there).
#pragma once

#include <vector>

#include "mapping/bev_grid.hpp"
#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {

/// A crossing polygon's frame: its long axis u (the longest edge's direction),
/// the axis v across it, and its extent along both about the vertices' mean.
struct CrossingAxes {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d u = Eigen::Vector2d::UnitX(), v = Eigen::Vector2d::UnitY();
  double lo = 0.0, hi = 0.0;  // along u, relative to the centre
  double half_width = 0.0;    // along v
};
CrossingAxes AxesOf(const RawElement& crossing);
std::vector<CrossingAxes> AxesOfAll(const std::vector<RawElement>& crossings);

/// Cuts every open line where it lies inside a crossing polygon grown by
/// `margin_m`; with `along_only`, only where the line runs along the
/// crossing's long axis (within 0.5 rad), so a kerb passing a zebra's short
/// end (a crossing across the ego's road) stays whole. The cut ends become
/// `cut_end` (for the b model: paint visibly stopping there, or just the
/// evidence); pieces shorter than `min_length_m` are dropped.
std::vector<RawElement> CutAtCrossings(std::vector<RawElement> lines,
                                       const std::vector<RawElement>& crossings, double margin_m,
                                       double min_length_m, bool along_only = false,
                                       EndKind cut_end = EndKind::kVisible);

/// Where dividers end at a zebra. Lane lines run up to it, while their paint
/// may stop short: a dashed line's last dash lies up to a gap before it, and
/// paint next to the stripes is worn or too faint to be found. A side road's
/// lane lines run on under its zebra to the junction.
struct ZebraEndOptions {
  double max_gap_m = 7.0;          // the paint stops at most this far before the zebra
  double margin_m = 0.0;           // the ego's road's dividers end this far outside it
  double side_road_past_m = 0.25;  // a side road's run this far beyond its far edge
};

/// Continues each divider whose end (cut at a crossing, or free: EndKind
/// kEvidence / kVisible) points across a crossing's long axis, within its
/// extent, and stops at most max_gap_m before it, straight on to where the
/// divider ends there (ZebraEndOptions); across the ego's heading (a side
/// road) through the zebra. The continued part has no evidence (its gap grows
/// along it); the end becomes EndKind::kAtCrossing.
void ContinueDividersToCrossings(std::vector<RawElement>* dividers,
                                 const std::vector<RawElement>& crossings,
                                 const ZebraEndOptions& o);

/// A zebra spans the road from kerb to kerb. A crossing (a 4-corner
/// rectangle) whose long-axis end stops short of a boundary, at most
/// `max_m` away along that axis, is grown to it: the stripes there were
/// hidden (a car, a pedestrian, their smear) or too faint to be found. The
/// growth is summed in `grown_m`; an end with no boundary within reach
/// counts in `open_ends` (for the b model: where the crossing ends is then
/// less sure).
void GrowCrossingsToBoundaries(std::vector<RawElement>* crossings,
                               const std::vector<RawElement>& boundaries, double max_m);

/// A side road's zebra lies across its mouth, kerb to kerb, and the side road's
/// kerbs leave the ego's road at the zebra's two ends. Seen from the ego's road
/// they are mostly hidden (the corner buildings, parked cars), while the kerb
/// of the ego's road stops at the mouth. A boundary whose free end
/// (EndKind::kEvidence, at least `min_length_m` long) runs along a crossing's
/// long axis, on its line, and stops at most a few metres before the zebra's
/// end, is continued round the corner: on to the zebra's end, then along the
/// crossing's short axis, away from the ego's road, to the range edge. The
/// added part is unseen (its gap grows along it) and the end becomes
/// EndKind::kExtended, so the b model gives it the spread of missing evidence.
void TurnKerbsIntoSideRoads(std::vector<RawElement>* boundaries,
                            const std::vector<RawElement>& crossings, const BevGrid& grid,
                            double min_length_m);

}  // namespace mapunc::mapping
