#include "tools/drive_camera_set.hpp"

#include <algorithm>
#include <utility>

#include "common/file_io.hpp"

namespace mapunc::tools {

mapping::CameraSet CameraSetAt(const drive::SceneInfo& scene, int64_t t,
                               const std::function<void(const std::string&)>& on_unreadable) {
  const drive::CameraSet near = scene.NearestCameraSet(t);
  mapping::CameraSet set;
  set.stamp_ns = t;
  set.ego_pose = scene.EgoPoseAt(t).Planar();
  for (int c = 0; c < kNumCameras; ++c) {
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

std::vector<AgentState> TrackedObjectsAt(const drive::TrackResampler& tracks, int64_t t) {
  const std::vector<int64_t>& ticks = tracks.TickStamps();
  if (ticks.empty()) return {};
  return tracks.TracksAt(std::clamp(t, ticks.front(), ticks.back())).agents;
}

}  // namespace mapunc::tools
