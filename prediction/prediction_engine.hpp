// The predictor without DDS: what the service (and every offline row that
// stands for it) does with each input.
//   map    -> prepared once (MapContext: global frame, lanes, boundary raster)
//   ego    -> kept; joins each tracks message as the agent kEgoTrackId
//   tracks -> histories updated, every agent (and the ego) predicted at the
//             tracks stamp, on the latest map unless it is missing, invalid or
//             older than max_map_age_s (then the kinematic fallback: DEGRADED).
// Bad input (NaN, out-of-order) is counted and skipped; nothing here throws.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_set>

#include "common/agent_types.hpp"
#include "common/config_reader.hpp"
#include "common/map_types.hpp"
#include "prediction/agent_history.hpp"
#include "prediction/goal_predictor.hpp"
#include "prediction/map_context.hpp"
#include "prediction/predictor_options.hpp"
#include "prediction/stamp_guard.hpp"

namespace mapunc::prediction {

struct EngineOutput {
  // The tracks message was dropped (late, a repeat, or implausibly far
  // ahead: `reason` says which); nothing is to be published for it.
  bool dropped = false;
  PredictionSet set;  // map_stamp_ns = 0 when no map was used
  bool map_used = false;
  bool map_uncertainty_used = false;
  bool degraded = false;
  std::string reason;  // why degraded or dropped
};

// What the engine adds to the core predictor (the `service:` keys it reads).
struct EngineOptions {
  bool predict_ego{};  // the ego joins every tracks message as agent kEgoTrackId
  // How tracks and ego stamps that stop moving forward are taken
  // (stamp_guard.hpp): a restarted replay starts the histories afresh.
  StampGuardOptions stamps;
};

/// Reads the engine's keys of the service's `service:` mapping (predict_ego,
/// max_stamp_back_s, max_stamp_ahead_s, new_timeline_confirm); throws
/// ConfigError naming the key. The caller reads the rest and calls Finish().
EngineOptions ParseEngineOptions(ConfigReader& service);

struct EngineCounters {
  uint64_t maps = 0, maps_invalid = 0, tracks = 0, ego_states = 0;
  uint64_t ego_rejected = 0;  // non-finite ego states
  uint64_t tracks_late = 0, ego_late = 0;
  uint64_t jumps = 0;     // a stream's time jumped ahead: a new timeline, the old one kept a while
  uint64_t returns = 0;   // ... and came back to the old one: the jump was a glitch, undone
  uint64_t restarts = 0;  // a stream's time went back: histories started afresh
  uint64_t ego_missing = 0;  // outputs without the ego although it is predicted
  uint64_t outputs = 0, fallback_outputs = 0;
};

class PredictionEngine {
 public:
  PredictionEngine(const PredictorOptions& predictor, const EngineOptions& engine);

  /// A new map (ego frame of map.ego_pose); `valid` false maps are not used.
  void OnMap(const VectorMap& map, bool valid);
  /// A new ego state; false (and `why`) when dropped: non-finite, late or
  /// repeated.
  bool OnEgo(const EgoState& ego, std::string* why = nullptr);
  /// Predicts everything the tracks message holds (plus the ego). A stamp
  /// far behind or far ahead of the last one is a new timeline: the histories
  /// start afresh (after a jump ahead the old ones are kept, and restored if
  /// the stream returns within a few messages: a glitch); a late or repeated
  /// one is dropped.
  /// With `only`, every agent still joins the histories but only those ids are predicted
  /// (offline scoring, where an agent without a full future is not scored).
  EngineOutput OnTracks(const TrackedObjects& tracks,
                        const std::unordered_set<uint32_t>* only = nullptr);

  /// The map OnTracks uses at `stamp_ns` (null: the kinematic fallback, `reason` says why).
  const MapContext* MapAt(int64_t stamp_ns, std::string* reason = nullptr) const;
  /// One agent's history at `stamp_ns` as the predictor sees it (diagnostics).
  bool TrackAt(uint32_t id, int64_t stamp_ns, AgentTrack* out) const {
    return history_.TrackAt(id, stamp_ns, out);
  }
  const GoalPredictor& predictor() const { return predictor_; }

  const EngineCounters& counters() const { return counters_; }
  const HistoryCounters& history_counters() const { return history_.counters(); }

 private:
  PredictorOptions options_;
  EngineOptions engine_;
  GoalPredictor predictor_;
  AgentHistoryBuffer history_;
  std::optional<MapContext> map_;
  std::optional<EgoState> ego_;
  StampGuard tracks_stamps_, ego_stamps_;
  // The histories before the tracks' last jump ahead, restored if they return.
  std::optional<AgentHistoryBuffer> history_before_jump_;
  EngineCounters counters_;
};

}  // namespace mapunc::prediction
