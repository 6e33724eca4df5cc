#include "prediction/prediction_engine.hpp"

#include <algorithm>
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

EngineOptions ParseEngineOptions(ConfigReader& service) {
  EngineOptions o;
  o.predict_ego = service.Bool("predict_ego");
  o.stamps.max_back_ns =
      static_cast<int64_t>(service.Double("max_stamp_back_s", 0.0, 3600.0) * 1e9);
  o.stamps.max_ahead_ns =
      static_cast<int64_t>(service.Double("max_stamp_ahead_s", 0.1, 3600.0) * 1e9);
  o.stamps.confirm = service.Int("new_timeline_confirm", 1, 1000);
  return o;
}

PredictionEngine::PredictionEngine(const PredictorOptions& predictor, const EngineOptions& engine)
    : options_(predictor),
      engine_(engine),
      predictor_(predictor),
      history_(predictor.history_steps, predictor.step_s),
      tracks_stamps_(engine.stamps),
      ego_stamps_(engine.stamps) {}

void PredictionEngine::OnMap(const VectorMap& map, bool valid) {
  ++counters_.maps;
  if (!valid) {
    ++counters_.maps_invalid;
    map_.reset();
    return;
  }
  map_ = MapContext::Build(map, options_);
}

bool PredictionEngine::OnEgo(const EgoState& ego, std::string* why) {
  const auto drop = [why](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (!FiniteEgo(ego)) {
    ++counters_.ego_rejected;
    return drop("ego state with a non-finite field");
  }
  ++counters_.ego_states;
  switch (ego_stamps_.Check(ego.stamp_ns)) {
    case StampVerdict::kLate:
      ++counters_.ego_late;
      return drop("ego stamp not after the last one (late or repeated)");
    case StampVerdict::kJump:  // the newest ego state is the one to use either way
      ++counters_.jumps;
      break;
    case StampVerdict::kReturn:
      ++counters_.returns;
      break;
    case StampVerdict::kRestart:
      ++counters_.restarts;
      break;
    case StampVerdict::kAccept:
      break;
  }
  ego_ = ego;
  return true;
}

const MapContext* PredictionEngine::MapAt(int64_t stamp_ns, std::string* reason) const {
  if (!map_) {
    if (reason) *reason = "no valid map";
    return nullptr;
  }
  const double age_s = (stamp_ns - map_->stamp_ns()) * 1e-9;
  if (std::abs(age_s) > options_.max_map_age_s) {
    if (reason) {
      std::ostringstream os;
      os << "map is stale (" << age_s << " s from the tracks)";
      *reason = os.str();
    }
    return nullptr;
  }
  return &*map_;
}

EngineOutput PredictionEngine::OnTracks(const TrackedObjects& tracks,
                                        const std::unordered_set<uint32_t>* only) {
  ++counters_.tracks;
  EngineOutput out;
  switch (tracks_stamps_.Check(tracks.stamp_ns)) {
    case StampVerdict::kLate:
      ++counters_.tracks_late;
      out.dropped = true;
      out.reason = "tracks stamp not after the last one (late or repeated)";
      return out;
    case StampVerdict::kJump:
      // The next scene of a recorded drive, or a glitch: start afresh, but
      // keep the histories in case the stream returns.
      ++counters_.jumps;
      history_before_jump_ = std::move(history_);
      history_ = AgentHistoryBuffer(options_.history_steps, options_.step_s);
      break;
    case StampVerdict::kReturn:
      // Back on the timeline before the jump: the jump was a glitch.
      ++counters_.returns;
      if (history_before_jump_) history_ = std::move(*history_before_jump_);
      history_before_jump_.reset();
      break;
    case StampVerdict::kRestart:
      // The source started again (a restarted or looped replay): what was
      // learnt on the old timeline would reject every new state as out of order.
      ++counters_.restarts;
      history_ = AgentHistoryBuffer(options_.history_steps, options_.step_s);
      break;
    case StampVerdict::kAccept:
      break;
  }
  TrackedObjects in = tracks;
  // The ego joins as one more agent, moved to the tracks stamp by its velocity.
  const int64_t max_ego_gap_ns = 200'000'000;
  const bool ego_near = ego_ && std::llabs(ego_->stamp_ns - tracks.stamp_ns) <= max_ego_gap_ns;
  if (engine_.predict_ego && ego_near)
    in.agents.push_back(EgoAsAgent(*ego_, (tracks.stamp_ns - ego_->stamp_ns) * 1e-9));
  history_.Update(in);
  auto agent_tracks = history_.TracksAt(tracks.stamp_ns);
  if (only)
    agent_tracks.erase(std::remove_if(agent_tracks.begin(), agent_tracks.end(),
                                      [only](const AgentTrack& t) { return !only->count(t.id); }),
                       agent_tracks.end());

  const MapContext* map = MapAt(tracks.stamp_ns, &out.reason);
  out.set = predictor_.PredictAll(agent_tracks, map, tracks.stamp_ns);
  out.map_used = map != nullptr;
  out.map_uncertainty_used = out.map_used && options_.use_map_uncertainty;
  out.degraded = !out.map_used;
  if (engine_.predict_ego && !ego_near) {
    // The ego is expected in every output: its absence is not OK.
    ++counters_.ego_missing;
    out.degraded = true;
    out.reason +=
        std::string(out.reason.empty() ? "" : "; ") + "no ego state within 0.2 s of the tracks";
  }
  ++counters_.outputs;
  if (!out.map_used) ++counters_.fallback_outputs;
  return out;
}

}  // namespace mapunc::prediction
