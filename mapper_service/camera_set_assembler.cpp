#include "mapper_service/camera_set_assembler.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::mapper_service {
namespace {

constexpr int64_t kReplayRestartNs = 1'000'000'000LL;  // a jump back this large: start over

int64_t FloorDiv(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

}  // namespace

CameraSetAssembler::CameraSetAssembler(const AssemblerOptions& options)
    : options_(options),
      max_skew_ns_(static_cast<int64_t>(options.max_skew_ms * 1e6)),
      set_wait_ns_(static_cast<int64_t>(options.set_wait_ms * 1e6)),
      ego_max_age_ns_(static_cast<int64_t>(options.ego_max_age_ms * 1e6)),
      slot_ns_(std::max<int64_t>(1, static_cast<int64_t>(std::llround(1e9 / options.rate_hz)))) {}

void CameraSetAssembler::SetRig(const std::vector<CameraCalibration>& rig) { rig_ = rig; }

const CameraCalibration* CameraSetAssembler::Calibration(const std::string& channel) const {
  const auto it = std::find_if(rig_.begin(), rig_.end(),
                               [&](const CameraCalibration& c) { return c.channel == channel; });
  return it == rig_.end() ? nullptr : &*it;
}

void CameraSetAssembler::Reset() {
  open_.reset();
  closed_.clear();
  last_used_stamp_.clear();
  last_slot_ = INT64_MIN;
}

bool CameraSetAssembler::AddImage(const std::string& channel, int64_t stamp_ns, int64_t wall_ns,
                                  mapping::CameraFrame frame, double decode_ms) {
  const CameraCalibration* cal = Calibration(channel);
  if (cal == nullptr) return false;
  if (auto it = last_used_stamp_.find(channel); it != last_used_stamp_.end()) {
    if (it->second - stamp_ns > kReplayRestartNs) {
      Reset();
    } else if (stamp_ns <= it->second) {
      ++counters_.frames_late;
      return true;
    }
  }
  // A repeat (or an older frame) of what the open round holds for this camera.
  if (open_) {
    const auto held = open_->frames.find(channel);
    if (held != open_->frames.end() && stamp_ns <= held->second.stamp_ns) {
      ++counters_.frames_late;
      return true;
    }
  }
  // A straggler of the round just closed (its sweep is already mapped).
  if (!closed_.empty() && stamp_ns - closed_.back().first_stamp_ns <= max_skew_ns_) {
    ++counters_.frames_late;
    return true;
  }
  if (open_ && std::llabs(stamp_ns - open_->first_stamp_ns) > max_skew_ns_) {
    if (stamp_ns < open_->first_stamp_ns) {  // older than the open round: too late for it
      ++counters_.frames_late;
      return true;
    }
    CloseOpenRound();
  }
  if (!open_) {
    open_.emplace();
    open_->first_stamp_ns = stamp_ns;
    open_->opened_wall_ns = wall_ns;
  }
  frame.calibration = *cal;
  frame.stamp_ns = stamp_ns;
  open_->frames[channel] = std::move(frame);
  open_->decode_ms += decode_ms;
  if (open_->frames.size() == rig_.size()) CloseOpenRound();
  return true;
}

void CameraSetAssembler::CloseOpenRound() {
  if (!open_) return;
  for (const auto& [channel, f] : open_->frames) {
    int64_t& last = last_used_stamp_[channel];
    last = std::max(last, f.stamp_ns);
  }
  ++counters_.sets_closed;
  closed_.push_back(std::move(*open_));
  open_.reset();
  while (closed_.size() > 2) closed_.pop_front();  // only the newest is ever mapped
}

std::optional<int64_t> CameraSetAssembler::OpenSetDeadline() const {
  if (!open_) return std::nullopt;
  return open_->opened_wall_ns + set_wait_ns_;
}

bool CameraSetAssembler::AddEgoPose(int64_t stamp_ns, const Pose2& pose) {
  if (!ego_.empty()) {
    if (stamp_ns == ego_.back().first) return false;  // repeated
    if (stamp_ns < ego_.back().first) {
      if (ego_.back().first - stamp_ns < kReplayRestartNs) return false;  // reordered
      ego_.clear();  // time jumped back (replay restarted)
      Reset();
    }
  }
  ego_.emplace_back(stamp_ns, pose);
  while (ego_.size() > 2 && ego_.back().first - ego_.front().first > 3'000'000'000LL)
    ego_.pop_front();
  return true;
}

std::optional<Pose2> CameraSetAssembler::EgoPoseAt(int64_t t) const {
  if (ego_.empty()) return std::nullopt;
  if (t <= ego_.front().first) {
    if (ego_.front().first - t > ego_max_age_ns_) return std::nullopt;
    return ego_.front().second;
  }
  if (t >= ego_.back().first) {
    if (t - ego_.back().first > ego_max_age_ns_) return std::nullopt;
    if (ego_.size() < 2) return ego_.back().second;
    // Extrapolate with the last motion (the set is usually a little newer).
    const auto& a = ego_[ego_.size() - 2];
    const auto& b = ego_.back();
    const double f = static_cast<double>(t - b.first) / std::max<int64_t>(1, b.first - a.first);
    return Pose2{b.second.x + f * (b.second.x - a.second.x),
                 b.second.y + f * (b.second.y - a.second.y),
                 WrapAngle(b.second.yaw + f * WrapAngle(b.second.yaw - a.second.yaw))};
  }
  const auto it = std::lower_bound(ego_.begin(), ego_.end(), t,
                                   [](const auto& e, int64_t v) { return e.first < v; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double f = static_cast<double>(t - a.first) / std::max<int64_t>(1, b.first - a.first);
  return Pose2{a.second.x + f * (b.second.x - a.second.x),
               a.second.y + f * (b.second.y - a.second.y),
               WrapAngle(a.second.yaw + f * WrapAngle(b.second.yaw - a.second.yaw))};
}

std::optional<AssembledSet> CameraSetAssembler::TakeReady(int64_t wall_now_ns) {
  if (open_ && wall_now_ns >= open_->opened_wall_ns + set_wait_ns_) CloseOpenRound();
  // Closed rounds not yet taken: all but the newest are superseded (the
  // mapper fell behind; mapping stale sets would only pile up latency).
  CameraRound* newest = nullptr;
  for (CameraRound& r : closed_) {
    if (r.taken) continue;
    if (newest != nullptr) {
      ++counters_.sets_superseded;
      newest->taken = true;
      newest->frames.clear();
    }
    newest = &r;
  }
  if (newest == nullptr) return std::nullopt;
  newest->taken = true;
  std::map<std::string, mapping::CameraFrame> frames;
  frames.swap(newest->frames);

  int64_t reference = INT64_MIN;
  for (const auto& [channel, f] : frames) reference = std::max(reference, f.stamp_ns);
  const int64_t slot = FloorDiv(reference, slot_ns_);
  if (slot <= last_slot_) {
    ++counters_.sets_skipped_for_rate;
    return std::nullopt;
  }
  last_slot_ = slot;

  AssembledSet out;
  out.set.stamp_ns = reference;
  out.decode_ms = newest->decode_ms;
  const std::optional<Pose2> ego = EgoPoseAt(reference);
  out.ego_ok = ego.has_value();
  out.set.ego_pose = ego.value_or(ego_.empty() ? Pose2{} : ego_.back().second);
  out.set.has_ego_pose = out.ego_ok;
  for (const auto& cal : rig_) {  // rig order, whatever the arrival order
    auto it = frames.find(cal.channel);
    if (it == frames.end()) {
      out.missing.push_back(cal.channel);
      continue;
    }
    mapping::CameraFrame f = std::move(it->second);
    if (out.ego_ok) {
      const std::optional<Pose2> p = EgoPoseAt(f.stamp_ns);
      if (p) f.has_ego_pose = true, f.ego_pose = *p;
    }
    out.set.cameras.push_back(std::move(f));
  }
  return out;
}

}  // namespace mapunc::mapper_service
