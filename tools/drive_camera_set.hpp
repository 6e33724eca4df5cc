// The mapper's input at one tick of a recorded drive: each camera's nearest
// frame (JPEG bytes as recorded) with its calibration and the ego pose at its
// own exposure. Shared by the offline commands (`mapunc map`, `mapunc experiment`).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "drive/nuscenes_drive.hpp"
#include "drive/track_resampler.hpp"
#include "mapping/mapper_interface.hpp"

namespace mapunc::tools {

/// Builds the camera set at time t; an image that cannot be read is left out
/// and reported through `on_unreadable` (its path). With `tilt_window_s` > 0
/// the set carries the body's tilt at t (mapping/body_tilt.hpp) from the
/// drive's ego poses at 10 Hz over that window before t, as the service
/// gets them from the ego-state topic.
mapping::CameraSet CameraSetAt(const drive::SceneInfo& scene, int64_t t, double tilt_window_s,
                               const std::function<void(const std::string&)>& on_unreadable);

/// The drive's annotated objects at time t, for the mapper's object mask (the
/// tracks topic's stand-in offline): interpolated between keyframes; before
/// the first keyframe or after the last, those of the nearest one (a drive of
/// one keyframe has its boxes at every tick).
std::vector<AgentState> TrackedObjectsAt(const drive::TrackResampler& tracks, int64_t t);

}  // namespace mapunc::tools
