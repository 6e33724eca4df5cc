// Tracked objects stand above the ground: the BEV takes every pixel for
// ground, so a parked car or a bus is smeared outward along the viewing rays
// and its edges read as kerbs and lane lines. Given the tracked boxes, every
// camera's image region a box covers (its footprint and everything above it,
// projected) is masked: no BEV cell is sampled from there, the cell falls
// back to another camera's view, to the BEV memory (where the ground was seen
// a moment ago) or stays unobserved (and lines across it carry the b of a gap).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "common/agent_types.hpp"
#include "common/geometry.hpp"
#include "mapping/ground_lookup.hpp"

namespace mapunc::mapping {

struct ObjectMaskOptions {
  double margin_m{};  // each box grown by this on every side (pose and size errors)
  double reach_m{};   // boxes farther than this from the ego are not masked
};

/// Per rig camera a CV_8UC1 mask at the working scale (255: covered by a
/// tracked box), empty for a camera no box is seen by. `objects` are in the
/// global frame (AgentState x, y, yaw, length, width, height; a box stands on
/// the ground, z is ignored); `ego_pose` is the ego's global pose at the
/// map's stamp.
std::vector<cv::Mat> ObjectMasks(const GroundLookup& lookup, const std::vector<AgentState>& objects,
                                 const Pose2& ego_pose, const ObjectMaskOptions& options,
                                 int* masked = nullptr);

}  // namespace mapunc::mapping
