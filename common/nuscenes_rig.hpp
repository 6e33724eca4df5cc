// The nuScenes camera rig (reference/nuscenes-rig.md): the one calibration
// the generator renders with and tests and benchmarks map with.
#pragma once

#include <vector>

#include "common/camera_model.hpp"

namespace mapunc {

/// One published calibration of nuScenes vehicle n015, 1600 x 900, kCameraChannels order.
std::vector<CameraCalibration> NuScenesRig();

}  // namespace mapunc
