// How much of an annotated object the six cameras see, for the nuScenes
// visibility levels (v0-40, v40-60, v60-80, v80-100): surface points of the
// box are tested against the camera frusta and against every other box
// between camera and point.
#pragma once

#include <vector>

#include "common/camera_model.hpp"

namespace mapunc::synth {

struct OccluderBox {
  Pose2 pose;  // footprint centre and heading
  double half_l = 1.0, half_w = 1.0, height = 1.0;
};

/// Fraction (0..1) of `target`'s camera-facing surface points not hidden by
/// `others` (which may contain target itself; it is skipped by index).
double VisibleFraction(int target, const std::vector<OccluderBox>& boxes, const Pose2& ego,
                       const std::vector<CameraCalibration>& rig);

/// nuScenes visibility token ("1".."4") for a visible fraction.
const char* VisibilityToken(double fraction);

}  // namespace mapunc::synth
