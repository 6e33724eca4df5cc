#include "predictor_service/prediction_engine.hpp"

#include <cmath>
#include <sstream>

namespace mapunc::predictor_service {
namespace {

bool FiniteEgo(const EgoState& e) {
  const double v[] = {e.pose.translation.x(),
                      e.pose.translation.y(),
                      e.pose.rotation.w(),
                      e.pose.rotation.z(),
                      e.vx_mps,
                      e.vy_mps};
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

PredictionEngine::PredictionEngine(const PredictorServiceConfig& config)
    : config_(config),
      predictor_(config.predictor),
      history_(config.predictor.history_steps, config.predictor.step_s) {}

void PredictionEngine::OnMap(const VectorMap& map, bool valid) {
  ++counters_.maps;
  if (!valid) {
    ++counters_.maps_invalid;
    map_.reset();
    return;
  }
  map_ = prediction::MapContext::Build(map, config_.predictor);
}

void PredictionEngine::OnEgo(const EgoState& ego) {
  if (!FiniteEgo(ego)) {
    ++counters_.ego_rejected;
    return;
  }
  ++counters_.ego_states;
  if (!ego_ || ego.stamp_ns >= ego_->stamp_ns) ego_ = ego;
}

EngineOutput PredictionEngine::OnTracks(const TrackedObjects& tracks) {
  ++counters_.tracks;
  EngineOutput out;
  TrackedObjects in = tracks;
  // The ego joins as one more agent, moved to the tracks stamp by its velocity.
  const int64_t max_ego_gap_ns = 200'000'000;
  if (config_.service.predict_ego && ego_ &&
      std::llabs(ego_->stamp_ns - tracks.stamp_ns) <= max_ego_gap_ns) {
    const double dt = (tracks.stamp_ns - ego_->stamp_ns) * 1e-9;
    AgentState a;
    a.id = config_.service.ego_track_id;
    a.cls = AgentClass::kVehicle;
    a.x_m = ego_->pose.translation.x() + ego_->vx_mps * dt;
    a.y_m = ego_->pose.translation.y() + ego_->vy_mps * dt;
    a.z_m = ego_->pose.translation.z();
    a.yaw_rad = WrapAngle(YawOf(ego_->pose.rotation) + ego_->yaw_rate_rps * dt);
    a.vx_mps = ego_->vx_mps;
    a.vy_mps = ego_->vy_mps;
    a.length_m = 4.5;
    a.width_m = 1.9;
    in.agents.push_back(a);
  }
  history_.Update(in);
  const auto agent_tracks = history_.TracksAt(tracks.stamp_ns);

  const prediction::MapContext* map = nullptr;
  if (!map_) {
    out.reason = "no valid map";
  } else {
    const double age_s = (tracks.stamp_ns - map_->stamp_ns()) * 1e-9;
    if (std::abs(age_s) > config_.predictor.max_map_age_s) {
      std::ostringstream os;
      os << "map is stale (" << age_s << " s from the tracks)";
      out.reason = os.str();
    } else {
      map = &*map_;
    }
  }
  out.set = predictor_.PredictAll(agent_tracks, map, tracks.stamp_ns);
  out.map_used = map != nullptr;
  out.map_uncertainty_used = out.map_used && config_.predictor.use_map_uncertainty;
  out.degraded = !out.map_used;
  ++counters_.outputs;
  if (!out.map_used) ++counters_.fallback_outputs;
  return out;
}

}  // namespace mapunc::predictor_service
