#include "prediction/agent_history.hpp"

#include <algorithm>
#include <cmath>

#include "common/geometry.hpp"

namespace mapunc::prediction {

bool IsFinite(const AgentState& a) {
  const double v[] = {a.x_m,    a.y_m,      a.z_m,     a.yaw_rad,  a.vx_mps,
                      a.vy_mps, a.length_m, a.width_m, a.height_m, a.existence_prob};
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

AgentHistoryBuffer::AgentHistoryBuffer(int history_steps, double step_s, double max_gap_s,
                                       double max_missing_s, double max_jump_speed_mps)
    : history_steps_(std::max(1, history_steps)),
      step_ns_(static_cast<int64_t>(std::llround(step_s * 1e9))),
      max_gap_ns_(static_cast<int64_t>(max_gap_s * 1e9)),
      max_missing_ns_(static_cast<int64_t>(max_missing_s * 1e9)),
      max_jump_speed_mps_(max_jump_speed_mps) {}

void AgentHistoryBuffer::Update(const TrackedObjects& tracks) {
  for (const AgentState& a : tracks.agents) Add(a, tracks.stamp_ns);
  Expire(tracks.stamp_ns);
}

void AgentHistoryBuffer::AddState(const AgentState& state, int64_t stamp_ns) {
  Add(state, stamp_ns);
}

void AgentHistoryBuffer::Add(const AgentState& a, int64_t stamp_ns) {
  if (!IsFinite(a)) {
    ++counters_.rejected_non_finite;
    return;
  }
  Entry& e = agents_[a.id];
  if (!e.samples.empty()) {
    const Sample& last = e.samples.back();
    const int64_t dt_ns = stamp_ns - last.stamp_ns;
    if (dt_ns <= 0) {
      ++counters_.rejected_out_of_order;
      return;
    }
    const double dt = dt_ns * 1e-9;
    const double jump = std::hypot(a.x_m - last.state.x_m, a.y_m - last.state.y_m);
    if (dt_ns > max_gap_ns_) {
      ++counters_.restarted_on_gap;
      e.samples.clear();
    } else if (jump > max_jump_speed_mps_ * dt + 2.0) {
      ++counters_.restarted_on_jump;  // an id reused, or a tracker glitch: not one motion
      e.samples.clear();
    }
  }
  e.samples.push_back({stamp_ns, a});
  // Keep one step more than the history spans, so resampling has both ends.
  const int64_t keep_ns = step_ns_ * history_steps_;
  while (e.samples.size() > 2 && e.samples.front().stamp_ns < stamp_ns - keep_ns - step_ns_)
    e.samples.pop_front();
}

void AgentHistoryBuffer::Expire(int64_t now_ns) {
  for (auto it = agents_.begin(); it != agents_.end();) {
    if (it->second.samples.empty() ||
        it->second.samples.back().stamp_ns < now_ns - max_missing_ns_) {
      ++counters_.forgotten;
      it = agents_.erase(it);
    } else {
      ++it;
    }
  }
}

bool AgentHistoryBuffer::TrackAt(uint32_t id, int64_t stamp_ns, AgentTrack* out) const {
  auto it = agents_.find(id);
  if (it == agents_.end() || it->second.samples.empty()) return false;
  const auto& s = it->second.samples;
  if (s.back().stamp_ns != stamp_ns) return false;
  const AgentState& cur = s.back().state;
  out->id = id;
  out->cls = cur.cls;
  out->length_m = cur.length_m;
  out->width_m = cur.width_m;
  out->history.clear();
  // Resample backwards from t0 at the fixed spacing, as far as samples reach.
  std::vector<HistoryStep> rev;
  size_t j = s.size() - 1;  // s[j].stamp >= t
  for (int k = 0; k < history_steps_; ++k) {
    const int64_t t = stamp_ns - k * step_ns_;
    if (t < s.front().stamp_ns) break;
    while (j > 0 && s[j - 1].stamp_ns >= t) --j;
    HistoryStep h;
    if (s[j].stamp_ns == t || j == 0) {
      const AgentState& a = s[j].state;
      h = {a.x_m, a.y_m, a.yaw_rad, a.vx_mps, a.vy_mps};
    } else {
      const AgentState& a0 = s[j - 1].state;
      const AgentState& a1 = s[j].state;
      const double w = double(t - s[j - 1].stamp_ns) / double(s[j].stamp_ns - s[j - 1].stamp_ns);
      h.x = a0.x_m + w * (a1.x_m - a0.x_m);
      h.y = a0.y_m + w * (a1.y_m - a0.y_m);
      h.yaw = WrapAngle(a0.yaw_rad + w * WrapAngle(a1.yaw_rad - a0.yaw_rad));
      h.vx = a0.vx_mps + w * (a1.vx_mps - a0.vx_mps);
      h.vy = a0.vy_mps + w * (a1.vy_mps - a0.vy_mps);
    }
    rev.push_back(h);
  }
  out->history.assign(rev.rbegin(), rev.rend());
  return true;
}

std::vector<AgentTrack> AgentHistoryBuffer::TracksAt(int64_t stamp_ns) const {
  std::vector<uint32_t> ids;
  for (const auto& kv : agents_)
    if (!kv.second.samples.empty() && kv.second.samples.back().stamp_ns == stamp_ns)
      ids.push_back(kv.first);
  std::sort(ids.begin(), ids.end());  // deterministic order
  std::vector<AgentTrack> out;
  out.reserve(ids.size());
  for (uint32_t id : ids) {
    AgentTrack t;
    if (TrackAt(id, stamp_ns, &t)) out.push_back(std::move(t));
  }
  return out;
}

}  // namespace mapunc::prediction
