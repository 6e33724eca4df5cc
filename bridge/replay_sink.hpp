// Where a replay goes. The runner decides what and when; a sink publishes.
// DdsSink (bridge/dds_sink.hpp) is the real one; tests use a recording sink.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "bridge/image_loader.hpp"
#include "common/agent_types.hpp"
#include "common/camera_model.hpp"
#include "common/map_types.hpp"
#include "drive/nuscenes_drive.hpp"

namespace mapunc::bridge {

class ReplaySummary;

class ReplaySink {
 public:
  virtual ~ReplaySink() = default;
  /// The cameras of the scene about to play (called when the rig changes).
  virtual bool PublishRig(const std::vector<CameraCalibration>& rig, int64_t stamp_ns) = 0;
  /// Loads one recorded image and publishes it stamped `stamp_ns`; a failed
  /// load says why (the runner reports, counts and skips it).
  virtual ImageResult PublishImage(const drive::CameraFrame& frame, int64_t stamp_ns) = 0;
  virtual bool PublishEgo(const EgoState& ego) = 0;
  virtual bool PublishTracks(const TrackedObjects& tracks) = 0;
  virtual bool PublishMap(const VectorMap& map) = 0;
  /// Lockstep: waits until downstream answered the cycle of tick `tick_ns`
  /// (whose newest image was `last_image_ns`, 0 if none). False on timeout or stop.
  virtual bool WaitForAnswer(int64_t tick_ns, int64_t last_image_ns,
                             std::chrono::nanoseconds timeout) = 0;
  /// Called after every event, from the replay thread.
  virtual void Poll(const ReplaySummary& summary) {}
};

}  // namespace mapunc::bridge
