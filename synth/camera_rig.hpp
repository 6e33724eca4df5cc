// The six-camera rig of the generated drives: the nuScenes vehicle n015
// calibration (1600x900, undistorted pinhole), so downstream code sees the
// same geometry as on real nuScenes data.
#pragma once

#include <vector>

#include "common/camera_model.hpp"
#include "common/nuscenes_rig.hpp"

namespace mapunc::synth {

using mapunc::NuScenesRig;  // calibrations in kCameraChannels order (common/nuscenes_rig.hpp)

/// Exposure offset of each camera after its keyframe's reference time (µs):
/// the real rig fires the cameras in sequence as the lidar sweeps past them.
int64_t CameraExposureOffsetUs(int camera_index);

}  // namespace mapunc::synth
