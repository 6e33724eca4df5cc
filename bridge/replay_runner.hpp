// The replay loop: scene by scene, the time-ordered events of its plan, paced
// by the Pacer, published through a ReplaySink; 10 Hz ticks carry the
// resampled ego state and tracks (and the ground-truth map with
// map_source: ground_truth); --lockstep waits for downstream after each tick;
// --loop starts over with stamps shifted so time keeps increasing.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "bridge/bridge_options.hpp"
#include "bridge/pacer.hpp"
#include "bridge/progress.hpp"
#include "bridge/replay_plan.hpp"
#include "bridge/replay_sink.hpp"
#include "bridge/replay_summary.hpp"
#include "drive/map_expansion.hpp"
#include "drive/nuscenes_drive.hpp"
#include "drive/track_resampler.hpp"

namespace mapunc::bridge {

class ReplayRunner {
 public:
  using StopFn = std::function<bool()>;
  /// Loads the map expansions the scenes need when map_source is ground_truth
  /// (throws DriveError naming a missing file). Throws on an unknown scene.
  ReplayRunner(const BridgeOptions& options, const drive::NuScenesDrive& drive, ReplaySink& sink,
               Pacer::SleepFn sleep, StopFn stop);

  /// Replays (until done, or stop) and returns what happened.
  ReplaySummary Run();
  const std::vector<const drive::SceneInfo*>& scenes() const { return scenes_; }

 private:
  bool PlayScene(const drive::SceneInfo& scene, int scene_index, int64_t offset_ns,
                 double pass_duration_s, double pass_done_s, ReplaySummary& summary);
  // The rig goes out when it changes and again every rig_period_s of replay
  // time: a transient-local sample alone is not enough, since a late-joining
  // reader can miss it (seen once with Fast DDS 2.9 on loopback: a mapper
  // waited a whole run for its rig), and a reader started after the bridge's
  // writer is gone has nothing to join.
  void PublishRig(int64_t stamp_ns, ReplaySummary& summary);
  void PublishTick(const drive::SceneInfo& scene, const drive::TrackResampler& resampler,
                   int64_t t_ns, int64_t offset_ns, ReplaySummary& summary);

  const BridgeOptions& options_;
  const drive::NuScenesDrive& drive_;
  ReplaySink& sink_;
  Pacer pacer_;
  StopFn stop_;
  Progress progress_;
  std::vector<const drive::SceneInfo*> scenes_;
  std::map<std::string, std::unique_ptr<drive::MapExpansion>> maps_;  // by location
  std::vector<CameraCalibration> last_rig_;
  int64_t last_rig_stamp_ns_ = 0;
  int64_t wall_start_ns_ = 0;
  double sim_done_s_ = 0.0;
};

}  // namespace mapunc::bridge
