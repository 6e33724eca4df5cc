// The mapper's input at one tick of a recorded drive: each camera's nearest
// frame (JPEG bytes as recorded) with its calibration and the ego pose at its
// own exposure. Shared by the offline commands (`mapunc map`, `mapunc experiment`).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include "common/file_io.hpp"
#include "drive/nuscenes_drive.hpp"
#include "mapping/mapper_interface.hpp"

namespace mapunc::tools {

/// Builds the camera set at time t; an image that cannot be read is left out
/// and reported through `on_unreadable` (its path).
inline mapping::CameraSet CameraSetAt(
    const drive::SceneInfo& scene, int64_t t,
    const std::function<void(const std::string&)>& on_unreadable) {
  const drive::CameraSet near = scene.NearestCameraSet(t);
  mapping::CameraSet set;
  set.stamp_ns = t;
  set.ego_pose = scene.EgoPoseAt(t).Planar();
  for (int c = 0; c < 6; ++c) {
    if (near.frame_index[c] < 0) continue;
    const drive::CameraFrame& f = scene.camera_frames[near.frame_index[c]];
    mapping::CameraFrame cf;
    cf.calibration = f.calibration;
    cf.stamp_ns = f.stamp_ns();
    cf.has_ego_pose = true;
    cf.ego_pose = scene.EgoPoseAt(f.stamp_ns()).Planar();
    if (!ReadFileBytes(f.image_path, &cf.jpeg)) {
      on_unreadable(f.image_path);
      continue;
    }
    set.cameras.push_back(std::move(cf));
  }
  return set;
}

}  // namespace mapunc::tools
