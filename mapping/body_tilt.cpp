#include "mapping/body_tilt.hpp"

#include <algorithm>
#include <cmath>

#include "common/geometry.hpp"

namespace mapunc::mapping {
namespace {

constexpr int64_t kSlackNs = 500'000'000;
// More tilt than a body rocks on its suspension (real poses: 0.004 rad rms,
// so about 4 sigma): a pose glitch, or a change of the road's slope the
// trailing mean has not caught up with yet. Undoing it would project the
// ground worse than not.
constexpr double kMaxTiltRad = 0.015;
// A set is usually a little newer than the newest pose (the ego states come
// at 10 Hz, the cameras in between): the tilt is extrapolated from the last
// two poses that far, and not beyond.
constexpr int64_t kMaxExtrapolationNs = 150'000'000;

Eigen::Vector2d TiltVector(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd tilt(QuatFromYaw(-YawOf(q)) * q);
  const Eigen::Vector3d v = tilt.angle() * tilt.axis();
  return {v.x(), v.y()};
}

Eigen::Matrix3d FromTiltVector(const Eigen::Vector2d& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, Eigen::Vector3d(v.x(), v.y(), 0.0) / angle).toRotationMatrix();
}

}  // namespace

void BodyTilt::Add(int64_t stamp_ns, const Eigen::Quaterniond& orientation) {
  if (!samples_.empty()) {
    const int64_t last = samples_.back().first;
    if (stamp_ns < last - window_ns_) {
      samples_.clear();  // time jumped back: a replay started over
    } else if (stamp_ns <= last) {
      return;
    }
  }
  samples_.emplace_back(stamp_ns, TiltVector(orientation.normalized()));
  // Kept: the window before the newest and half a second more (the sets are
  // a little older than the newest pose).
  while (samples_.size() > 2 && samples_.back().first - samples_[1].first > window_ns_ + kSlackNs)
    samples_.pop_front();
}

std::optional<BodyTiltAngles> BodyTilt::At(int64_t stamp_ns) const {
  if (samples_.empty() || window_ns_ <= 0) return std::nullopt;
  // The tilt now: interpolated between the samples around it, extrapolated a
  // little past the last one.
  Eigen::Vector2d now = samples_.back().second;
  if (stamp_ns > samples_.back().first) {
    const int64_t ahead = stamp_ns - samples_.back().first;
    if (ahead > kMaxExtrapolationNs) return std::nullopt;
    if (samples_.size() >= 2) {
      const auto& a = samples_[samples_.size() - 2];
      const auto& b = samples_.back();
      now += (b.second - a.second) * (static_cast<double>(ahead) / (b.first - a.first));
    }
  } else if (stamp_ns < samples_.back().first) {
    const auto it = std::lower_bound(samples_.begin(), samples_.end(), stamp_ns,
                                     [](const auto& s, int64_t t) { return s.first < t; });
    if (it == samples_.begin()) {
      now = it->second;
    } else {
      const auto& a = *(it - 1);
      const double w =
          static_cast<double>(stamp_ns - a.first) / static_cast<double>(it->first - a.first);
      now = (1.0 - w) * a.second + w * it->second;
    }
  }
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  int64_t oldest = stamp_ns;
  for (const auto& [t, v] : samples_) {
    if (t > stamp_ns || t < stamp_ns - window_ns_) continue;
    sum += v;
    ++n;
    oldest = std::min(oldest, t);
  }
  // A mean over less than half the window is no slow mean yet (the first
  // second of a drive, a single frame): the tilt is not known.
  if (n == 0 || stamp_ns - oldest < window_ns_ / 2) return std::nullopt;
  // The body against the road: the slow orientation's inverse times the present one.
  const Eigen::Matrix3d body = FromTiltVector(sum / n).transpose() * FromTiltVector(now);
  BodyTiltAngles a;
  a.pitch_rad = std::asin(std::clamp(body(0, 2), -1.0, 1.0));
  a.roll_rad = std::atan2(-body(1, 2), body(2, 2));
  if (!(std::abs(a.pitch_rad) <= kMaxTiltRad && std::abs(a.roll_rad) <= kMaxTiltRad))
    return std::nullopt;
  return a;
}

}  // namespace mapunc::mapping
