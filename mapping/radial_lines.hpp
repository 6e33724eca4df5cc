// Lines along a camera's viewing rays. The BEV assumes every pixel is ground,
// so a car, a pedestrian or a building is smeared outward along the rays of
// the camera that saw it, and the smear's edges are straight lines pointing
// back at the camera. A road edge never runs through the rig (the ego stands
// on the road), and a painted line does so only when the ego drives along or
// across it. Such lines are the commonest false boundaries and dividers.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace mapunc::mapping {

/// True when the straight line fitted to `line` (it must be straight: no point
/// farther than `max_bend_m` from the fit) passes within `radius_m` of the
/// camera rig, the segment from (0, 0) to (`rig_length_m`, 0) of the ego
/// frame (the cameras sit between the rear axle and the windscreen).
bool PointsAtRig(const std::vector<Eigen::Vector2d>& line, double radius_m,
                 double rig_length_m = 1.8, double max_bend_m = 0.5);

/// The angle (rad, 0..pi/2) between the line's fitted direction and the ego's x axis.
double AngleToHeading(const std::vector<Eigen::Vector2d>& line);

}  // namespace mapunc::mapping
