// Lines against zebra crossings. Lane paint stops at a zebra and starts again
// after it, and a kerb never runs along one; the extraction's dividers and
// boundaries are cut where they do anyway (continued through a car's smear,
// joined straight across the mouth of a side road, whose crossing lies there).
#pragma once

#include <vector>

#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {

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

/// A zebra spans the road from kerb to kerb. A crossing (a 4-corner
/// rectangle) whose long-axis end stops short of a boundary, at most
/// `max_m` away along that axis, is grown to it: the stripes there were
/// hidden (a car, a pedestrian, their smear) or too faint to be found.
void GrowCrossingsToBoundaries(std::vector<RawElement>* crossings,
                               const std::vector<RawElement>& boundaries, double max_m);

}  // namespace mapunc::mapping
