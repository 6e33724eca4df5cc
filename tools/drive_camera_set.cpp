#include "tools/drive_camera_set.hpp"

#include <algorithm>
#include <utility>

#include "common/file_io.hpp"
#include "mapping/body_tilt.hpp"

namespace mapunc::tools {

mapping::CameraSet CameraSetAt(const drive::SceneInfo& scene, int64_t t, double tilt_window_s,
                               const std::function<void(const std::string&)>& on_unreadable) {
  const drive::CameraSet near = scene.NearestCameraSet(t);
  mapping::CameraSet set;
  set.stamp_ns = t;
  set.ego_pose = scene.EgoPoseAt(t).Planar();
  if (tilt_window_s > 0.0 && !scene.ego_poses.empty()) {
    constexpr int64_t kTickNs = 100'000'000;  // the ego-state topic's rate
    const int64_t first = scene.ego_poses.front().timestamp_us * 1000;
    mapping::BodyTilt tilt(tilt_window_s);
    for (int64_t k = static_cast<int64_t>(tilt_window_s * 1e9) / kTickNs; k >= 0; --k)
      if (t - k * kTickNs >= first)
        tilt.Add(t - k * kTickNs, scene.EgoPoseAt(t - k * kTickNs).rotation);
    set.body_tilt = tilt.At(t);
  }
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
