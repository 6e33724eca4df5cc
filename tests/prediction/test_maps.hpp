// Hand-built maps and tracks for the prediction tests.
#pragma once

#include <vector>

#include "common/map_types.hpp"
#include "prediction/agent_history.hpp"

namespace mapunc::prediction::testing {

/// An element of class `cls` with vertices along the given points, every
/// vertex with scales (b_x, b_y) in the map frame.
MapElement Line(uint32_t id, MapClass cls, const std::vector<Eigen::Vector2d>& pts, double b_x,
                double b_y, int n = 20);

/// A map in the ego frame of `ego_pose` (pass identity for a global map).
VectorMap MakeMap(std::vector<MapElement> elements, Pose2 ego_pose = {});

/// An agent driving at constant speed along its heading, history of `steps`.
AgentTrack StraightTrack(uint32_t id, AgentClass cls, double x, double y, double yaw, double speed,
                         int steps = 20, double step_s = 0.1);

}  // namespace mapunc::prediction::testing
