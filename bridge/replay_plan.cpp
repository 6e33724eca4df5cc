#include "bridge/replay_plan.hpp"

namespace mapunc::bridge {

ScenePlan PlanScene(const drive::SceneInfo& scene, const std::vector<int64_t>& ticks) {
  ScenePlan p;
  p.scene = &scene;
  p.ticks = ticks;
  p.events.reserve(scene.camera_frames.size() + ticks.size());
  size_t i = 0, k = 0;
  while (i < scene.camera_frames.size() || k < ticks.size()) {
    const bool take_image = k >= ticks.size() || (i < scene.camera_frames.size() &&
                                                  scene.camera_frames[i].stamp_ns() <= ticks[k]);
    if (take_image) {
      p.events.push_back(
          {ReplayEvent::kImage, scene.camera_frames[i].stamp_ns(), static_cast<int>(i)});
      ++i;
    } else {
      p.events.push_back({ReplayEvent::kTick, ticks[k], static_cast<int>(k)});
      ++k;
    }
  }
  if (!p.events.empty()) {
    p.start_ns = p.events.front().t_ns;
    p.end_ns = p.events.back().t_ns;
  }
  return p;
}

}  // namespace mapunc::bridge
