#include "bridge/replay_plan.hpp"

#include <algorithm>
#include <stdexcept>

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

std::vector<const drive::SceneInfo*> SelectScenes(const drive::NuScenesDrive& drive,
                                                  const std::vector<std::string>& names) {
  std::vector<const drive::SceneInfo*> out;
  if (names.empty()) {
    for (const auto& s : drive.scenes()) out.push_back(&s);
    return out;
  }
  for (const std::string& n : names) {
    const drive::SceneInfo* s = drive.FindScene(n);
    if (!s) {
      std::string known;
      for (const auto& sc : drive.scenes()) known += (known.empty() ? "" : ", ") + sc.name;
      throw std::runtime_error("scene '" + n + "' is not in " + drive.dataroot() + "/" +
                               drive.version() + " (scenes: " + known + ")");
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace mapunc::bridge
