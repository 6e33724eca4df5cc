// What a replay publishes, in order: per scene, every camera frame at its
// recorded time and the 10 Hz ticks (ego state, tracks, optional map),
// merged into one time-ordered event list. A frame and a tick at the same
// time: the frame first, so a tick's cycle holds the images up to it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drive/nuscenes_drive.hpp"

namespace mapunc::bridge {

struct ReplayEvent {
  enum Kind { kImage, kTick };
  Kind kind = kImage;
  int64_t t_ns = 0;  // recorded time
  int index = 0;     // kImage: index into SceneInfo::camera_frames; kTick: index into ticks
};

struct ScenePlan {
  const drive::SceneInfo* scene = nullptr;
  std::vector<int64_t> ticks;       // 10 Hz tick times
  std::vector<ReplayEvent> events;  // ascending time
  int64_t start_ns = 0;             // first event
  int64_t end_ns = 0;               // last event
  double duration_s() const { return 1e-9 * static_cast<double>(end_ns - start_ns); }
  size_t image_count() const { return events.size() - ticks.size(); }
};

/// Merges a scene's camera frames and tick times.
ScenePlan PlanScene(const drive::SceneInfo& scene, const std::vector<int64_t>& ticks);

}  // namespace mapunc::bridge
