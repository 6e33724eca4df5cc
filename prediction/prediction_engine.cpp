#include "prediction/prediction_engine.hpp"

#include <cmath>
#include <sstream>

namespace mapunc::prediction {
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

PredictionEngine::PredictionEngine(const PredictorOptions& predictor, const EngineOptions& engine)
    : options_(predictor),
      engine_(engine),
      predictor_(predictor),
      history_(predictor.history_steps, predictor.step_s) {}

void PredictionEngine::OnMap(const VectorMap& map, bool valid) {
  ++counters_.maps;
  if (!valid) {
    ++counters_.maps_invalid;
    map_.reset();
    return;
  }
  map_ = MapContext::Build(map, options_);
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
  if (engine_.predict_ego && ego_ && std::llabs(ego_->stamp_ns - tracks.stamp_ns) <= max_ego_gap_ns)
    in.agents.push_back(EgoAsAgent(*ego_, (tracks.stamp_ns - ego_->stamp_ns) * 1e-9));
  history_.Update(in);
  const auto agent_tracks = history_.TracksAt(tracks.stamp_ns);

  const MapContext* map = nullptr;
  if (!map_) {
    out.reason = "no valid map";
  } else {
    const double age_s = (tracks.stamp_ns - map_->stamp_ns()) * 1e-9;
    if (std::abs(age_s) > options_.max_map_age_s) {
      std::ostringstream os;
      os << "map is stale (" << age_s << " s from the tracks)";
      out.reason = os.str();
    } else {
      map = &*map_;
    }
  }
  out.set = predictor_.PredictAll(agent_tracks, map, tracks.stamp_ns);
  out.map_used = map != nullptr;
  out.map_uncertainty_used = out.map_used && options_.use_map_uncertainty;
  out.degraded = !out.map_used;
  ++counters_.outputs;
  if (!out.map_used) ++counters_.fallback_outputs;
  return out;
}

}  // namespace mapunc::prediction
