#include "bridge/replay_runner.hpp"

#include <algorithm>
#include <cmath>

#include "common/log.hpp"
#include "common/time.hpp"
#include "dds/topic_registry.hpp"
#include "drive/ground_truth_map.hpp"

namespace mapunc::bridge {

namespace {
constexpr size_t kMaxMapElements = 256;  // idl/mapunc_map.idl
}  // namespace

ReplayRunner::ReplayRunner(const BridgeOptions& options, const drive::NuScenesDrive& drive,
                           ReplaySink& sink, Pacer::SleepFn sleep, StopFn stop)
    : options_(options),
      drive_(drive),
      sink_(sink),
      pacer_(options.rate, std::move(sleep)),
      stop_(std::move(stop)),
      progress_(options.progress, options.log_interval_s) {
  scenes_ = drive.SelectScenes(options.scenes);
  if (options.map_source == MapSource::kGroundTruth) {
    for (const drive::SceneInfo* s : scenes_) {
      if (maps_.count(s->location)) continue;
      const std::string path = drive.MapExpansionPath(s->location);
      LOG_INFO("bridge", "loading map expansion " << path);
      maps_[s->location] = std::make_unique<drive::MapExpansion>(drive::MapExpansion::Load(path));
    }
  }
}

void ReplayRunner::PublishRig(int64_t stamp_ns, ReplaySummary& summary) {
  if (sink_.PublishRig(last_rig_, stamp_ns))
    summary.CountMessage(dds::kCameraRigTopic);
  else
    summary.CountSkip("camera_rig_rejected");
  last_rig_stamp_ns_ = stamp_ns;
}

void ReplayRunner::PublishTick(const drive::SceneInfo& scene,
                               const drive::TrackResampler& resampler, int64_t t_ns,
                               int64_t offset_ns, ReplaySummary& summary) {
  EgoState ego = resampler.EgoAt(t_ns);
  ego.stamp_ns += offset_ns;
  if (sink_.PublishEgo(ego))
    summary.CountMessage(dds::kEgoStateTopic);
  else
    summary.CountSkip("ego_state_rejected");
  TrackedObjects tracks = resampler.TracksAt(t_ns);
  tracks.stamp_ns += offset_ns;
  if (tracks.agents.size() > 1024) {
    summary.CountSkip("tracks_truncated");
    tracks.agents.resize(1024);
  }
  if (sink_.PublishTracks(tracks))
    summary.CountMessage(dds::kTracksTopic);
  else
    summary.CountSkip("tracks_rejected");
  if (options_.map_source == MapSource::kGroundTruth) {
    const drive::MapExpansion& map = *maps_.at(scene.location);
    VectorMap m = drive::ExtractGroundTruthMap(map, ego.pose.Planar(), t_ns + offset_ns,
                                               options_.ground_truth);
    if (m.elements.size() > kMaxMapElements) {
      LOG_WARN("bridge", scene.name << ": ground-truth map at " << t_ns << " has "
                                    << m.elements.size() << " elements; the first "
                                    << kMaxMapElements << " are published");
      m.elements.resize(kMaxMapElements);
      summary.CountSkip("map_elements_truncated");
    }
    if (sink_.PublishMap(m))
      summary.CountMessage(dds::kMapTopic);
    else
      summary.CountSkip("map_rejected");
  }
}

bool ReplayRunner::PlayScene(const drive::SceneInfo& scene, int scene_index, int64_t offset_ns,
                             double pass_duration_s, double pass_done_s, ReplaySummary& summary) {
  const drive::TrackResampler resampler(scene, options_.resample);
  const ScenePlan plan = PlanScene(scene, resampler.TickStamps());
  if (plan.events.empty()) {
    LOG_WARN("bridge", scene.name << ": nothing to replay (no camera frames, no keyframes)");
    summary.AddScene(scene.name, 0.0);
    return true;
  }
  std::vector<CameraCalibration> rig;
  for (int c = 0; c < kNumCameras; ++c)
    if (scene.has_camera[c]) rig.push_back(scene.rig[c]);
  if (!SameRig(rig, last_rig_)) {
    last_rig_ = rig;
    PublishRig(plan.start_ns + offset_ns, summary);
  }
  LOG_INFO("bridge", "scene " << scene.name << " (" << scene.condition << ", " << scene.location
                              << "): " << plan.image_count() << " images, " << plan.ticks.size()
                              << " ticks, " << plan.duration_s() << " s");
  pacer_.Reanchor(plan.start_ns);
  if (wall_start_ns_ == 0) wall_start_ns_ = MonoNowNs();
  int64_t last_image_ns = 0;
  bool stopped = false;
  int64_t reached_ns = plan.start_ns;
  ProgressState ps;
  ps.scene = scene.name;
  ps.scene_index = scene_index;
  ps.scene_count = static_cast<int>(scenes_.size());
  ps.scene_duration_s = plan.duration_s();
  for (const ReplayEvent& ev : plan.events) {
    if (stop_() || !pacer_.WaitFor(ev.t_ns)) {
      stopped = true;
      break;
    }
    if (ev.kind == ReplayEvent::kImage) {
      const drive::CameraFrame& f = scene.camera_frames[ev.index];
      const ImageResult r = sink_.PublishImage(f, f.stamp_ns() + offset_ns);
      if (r.ok()) {
        summary.CountMessage(dds::CameraImageTopic(f.channel));
        last_image_ns = f.stamp_ns() + offset_ns;
      } else {
        LOG_WARN("bridge", scene.name << " " << f.channel << " frame " << f.token
                                      << " skipped: " << r.message);
        summary.CountSkip(std::string("image_") + ImageStatusName(r.status));
      }
    } else {
      const int64_t t = plan.ticks[ev.index];
      if (options_.rig_period_s > 0 && !last_rig_.empty() &&
          1e-9 * static_cast<double>(t + offset_ns - last_rig_stamp_ns_) >= options_.rig_period_s)
        PublishRig(t + offset_ns, summary);
      PublishTick(scene, resampler, t, offset_ns, summary);
      if (options_.lockstep.enabled) {
        const auto timeout = std::chrono::nanoseconds(
            static_cast<int64_t>(std::llround(options_.lockstep.timeout_s * 1e9)));
        if (sink_.WaitForAnswer(t + offset_ns, last_image_ns, timeout)) {
          summary.CountLockstepAnswer();
        } else if (!stop_()) {
          summary.CountLockstepTimeout();
          LOG_WARN("bridge", scene.name << ": no answer on " << options_.lockstep.topic
                                        << " for the cycle at " << t + offset_ns << " within "
                                        << options_.lockstep.timeout_s << " s; going on");
        }
        pacer_.Reanchor(ev.t_ns);
      }
    }
    reached_ns = ev.t_ns;
    const double wall_s = 1e-9 * static_cast<double>(MonoNowNs() - wall_start_ns_);
    ps.scene_time_s = 1e-9 * static_cast<double>(ev.t_ns - plan.start_ns);
    ps.overall_fraction =
        pass_duration_s > 0 ? (pass_done_s + ps.scene_time_s) / pass_duration_s : 1.0;
    ps.achieved_rate = wall_s > 0 ? (sim_done_s_ + ps.scene_time_s) / wall_s : 0.0;
    progress_.Update(ps);
    sink_.Poll(summary);
  }
  progress_.Update(ps, /*force=*/true);
  const double played_s = 1e-9 * static_cast<double>(reached_ns - plan.start_ns);
  summary.AddScene(scene.name, played_s);
  sim_done_s_ += played_s;
  return !stopped;
}

ReplaySummary ReplayRunner::Run() {
  ReplaySummary summary;
  summary.SetRequestedRate(options_.rate);
  // Plans only for the pass length and the loop offset.
  int64_t lo = INT64_MAX, hi = INT64_MIN;
  double pass_s = 0.0;
  for (const drive::SceneInfo* s : scenes_) {
    lo = std::min(lo, s->start_ns());
    hi = std::max(hi, s->end_ns());
    pass_s += s->duration_s();
  }
  const int64_t tick_ns = static_cast<int64_t>(std::llround(1e9 / options_.resample.rate_hz));
  const int64_t loop_span = scenes_.empty() ? 0 : hi - lo + tick_ns;
  bool go_on = true;
  for (int64_t pass = 0; go_on; ++pass) {
    double done_s = 0.0;
    for (size_t i = 0; i < scenes_.size() && go_on; ++i) {
      go_on =
          PlayScene(*scenes_[i], static_cast<int>(i), pass * loop_span, pass_s, done_s, summary);
      done_s += scenes_[i]->duration_s();
    }
    if (!options_.loop || scenes_.empty()) break;
    if (go_on) LOG_INFO("bridge", "pass " << pass + 1 << " done; looping");
  }
  progress_.Finish();
  summary.SetWallSeconds(
      wall_start_ns_ == 0 ? 0.0 : 1e-9 * static_cast<double>(MonoNowNs() - wall_start_ns_));
  return summary;
}

}  // namespace mapunc::bridge
