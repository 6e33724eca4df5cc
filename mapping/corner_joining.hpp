// Road-edge corners at junctions. Where a side road meets the ego's road the
// kerb turns through a right angle, and the ground truth's boundary is one
// line around the corner (the outline of the drivable area). The region
// outline is cut at sharp turns (that is how parked cars and smears are told
// apart from kerbs), and a kerb line is straight, so a corner arrives as two
// straight legs; continued straight to the range edge, each would run across
// the mouth of the side road. Joined at the corner, the legs become one line
// whose only free ends are the legs' far ends.
#pragma once

#include <vector>

#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {

struct CornerOptions {
  double max_gap_m = 3.0;       // each leg's end at most this far from the corner point
  double min_leg_m = 5.0;       // both legs at least this long (a car's outline is shorter)
  double min_angle_rad = 1.05;  // the turn between the legs: 60 ...
  double max_angle_rad = 2.09;  // ... 120 degrees
};

/// Joins pairs of open lines whose free ends (EndKind::kEvidence) meet at a
/// corner: the lines through the two ends cross within max_gap_m of both
/// ends, at a turn of min..max angle. The corner point is inserted; greedy by
/// the smaller distance, repeated until no pair is left.
std::vector<RawElement> JoinCorners(std::vector<RawElement> lines, const CornerOptions& o = {});

}  // namespace mapunc::mapping
