#include "mapper_service/camera_set_assembler.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::mapper_service {

CameraSetAssembler::CameraSetAssembler(double max_skew_ms, double max_input_age_ms,
                                       double ego_max_age_ms)
    : max_skew_ns_(static_cast<int64_t>(max_skew_ms * 1e6)),
      max_age_ns_(static_cast<int64_t>(max_input_age_ms * 1e6)),
      ego_max_age_ns_(static_cast<int64_t>(ego_max_age_ms * 1e6)) {}

void CameraSetAssembler::SetRig(const std::vector<CameraCalibration>& rig) { rig_ = rig; }

bool CameraSetAssembler::AddImage(const std::string& channel, int64_t stamp_ns,
                                  std::vector<uint8_t> jpeg, cv::Mat decoded) {
  const bool known = std::any_of(rig_.begin(), rig_.end(),
                                 [&](const CameraCalibration& c) { return c.channel == channel; });
  if (!known && !rig_.empty()) return false;
  Frame& f = latest_[channel];
  if (stamp_ns < f.stamp_ns) return true;  // out of order: keep the newer one
  f.stamp_ns = stamp_ns;
  f.jpeg = std::move(jpeg);
  f.decoded = std::move(decoded);
  return true;
}

void CameraSetAssembler::AddEgoPose(int64_t stamp_ns, const Pose2& pose) {
  if (!ego_.empty()) {
    if (stamp_ns == ego_.back().first) {
      ego_.back().second = pose;
      return;
    }
    if (stamp_ns < ego_.back().first) {
      if (ego_.back().first - stamp_ns < 1'000'000'000LL) return;  // reordered: ignore
      ego_.clear();  // time jumped back (replay restarted)
      latest_.clear();
      last_reference_ns_ = 0;
    }
  }
  ego_.emplace_back(stamp_ns, pose);
  while (ego_.size() > 2 && ego_.back().first - ego_.front().first > 3'000'000'000LL)
    ego_.pop_front();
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

std::optional<AssembledSet> CameraSetAssembler::Assemble() {
  if (rig_.empty()) return std::nullopt;
  int64_t reference = 0;
  for (const auto& cal : rig_) {
    const auto it = latest_.find(cal.channel);
    if (it != latest_.end()) reference = std::max(reference, it->second.stamp_ns);
  }
  if (reference == 0 || reference <= last_reference_ns_) return std::nullopt;
  last_reference_ns_ = reference;
  AssembledSet out;
  out.set.stamp_ns = reference;
  const std::optional<Pose2> ego = EgoPoseAt(reference);
  out.ego_ok = ego.has_value();
  out.set.ego_pose = ego.value_or(ego_.empty() ? Pose2{} : ego_.back().second);
  for (const auto& cal : rig_) {
    const auto it = latest_.find(cal.channel);
    if (it == latest_.end() || reference - it->second.stamp_ns > max_skew_ns_ ||
        (it->second.jpeg.empty() && it->second.decoded.empty())) {
      out.missing.push_back(cal.channel);
      continue;
    }
    mapping::CameraFrame f;
    f.calibration = cal;
    f.stamp_ns = it->second.stamp_ns;
    f.jpeg = it->second.jpeg;
    f.image = it->second.decoded;
    if (out.ego_ok) {
      const std::optional<Pose2> p = EgoPoseAt(f.stamp_ns);
      if (p) f.has_ego_pose = true, f.ego_pose = *p;
    }
    out.set.cameras.push_back(std::move(f));
  }
  // Frames too old to ever join a set again are released.
  for (auto it = latest_.begin(); it != latest_.end();) {
    if (reference - it->second.stamp_ns > max_age_ns_)
      it = latest_.erase(it);
    else
      ++it;
  }
  return out;
}

}  // namespace mapunc::mapper_service
