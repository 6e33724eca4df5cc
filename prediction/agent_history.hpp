// Per-agent history built from the tracks topic: the last 2 s of states at a
// fixed 10 Hz, resampled from whatever arrived. Tracks that appear start a
// short history; a skipped step is bridged by interpolation; a gap longer than
// `max_gap_s` or a jump no agent could drive restarts the history; an agent not
// seen for `max_missing_s` is forgotten. Non-finite input is rejected and counted.
#pragma once

#include <cstdint>
#include <deque>
#include <unordered_map>
#include <vector>

#include "common/agent_types.hpp"

namespace mapunc::prediction {

/// One resampled history step (global frame).
struct HistoryStep {
  double x = 0.0, y = 0.0, yaw = 0.0, vx = 0.0, vy = 0.0;
};

/// An agent as the predictor sees it: its class, size, and history at fixed
/// spacing, oldest first, the last entry at the prediction time t0.
struct AgentTrack {
  uint32_t id = 0;
  AgentClass cls = AgentClass::kOther;
  double length_m = 0.0, width_m = 0.0;
  std::vector<HistoryStep> history;  // 1..history_steps entries
};

struct HistoryCounters {
  uint64_t rejected_non_finite = 0;  // agents with NaN/inf fields
  uint64_t rejected_out_of_order = 0;
  uint64_t restarted_on_jump = 0;
  uint64_t restarted_on_gap = 0;
  uint64_t forgotten = 0;
};

/// True if every numeric field of the agent is finite.
bool IsFinite(const AgentState& a);

class AgentHistoryBuffer {
 public:
  AgentHistoryBuffer(int history_steps, double step_s, double max_gap_s = 1.0,
                     double max_missing_s = 1.0, double max_jump_speed_mps = 60.0);

  /// Adds one tracks message. Messages older than the last one are ignored.
  void Update(const TrackedObjects& tracks);
  /// Adds one state of one agent (used for the ego, whose states come apart).
  void AddState(const AgentState& state, int64_t stamp_ns);
  /// Forgets agents not seen since `now_ns - max_missing_s`.
  void Expire(int64_t now_ns);

  /// Tracks of every agent seen at exactly `stamp_ns`, history resampled to the
  /// fixed spacing ending at `stamp_ns`.
  std::vector<AgentTrack> TracksAt(int64_t stamp_ns) const;
  /// One agent's track at `stamp_ns`; false if it is not known at that time.
  bool TrackAt(uint32_t id, int64_t stamp_ns, AgentTrack* out) const;

  const HistoryCounters& counters() const { return counters_; }
  size_t size() const { return agents_.size(); }

 private:
  struct Sample {
    int64_t stamp_ns;
    AgentState state;
  };
  struct Entry {
    std::deque<Sample> samples;  // increasing stamps
  };
  void Add(const AgentState& a, int64_t stamp_ns);

  int history_steps_;
  int64_t step_ns_;
  int64_t max_gap_ns_;
  int64_t max_missing_ns_;
  double max_jump_speed_mps_;
  std::unordered_map<uint32_t, Entry> agents_;
  HistoryCounters counters_;
};

}  // namespace mapunc::prediction
