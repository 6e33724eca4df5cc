// The body's tilt against the road, from the ego pose. A recorded or
// localised ego pose holds the body's pitch and roll in the world; its slow
// part is the road's own slope and camber, which the cameras ride on, the
// rest is the body moving on its suspension, which tilts every camera against
// the road while the calibration the BEV is projected with stays put (ground
// 20 m ahead lands ~1 m off along the viewing rays, differently each frame,
// and the BEV memory fuses those frames). So the tilt is the orientation's
// pitch and roll less their mean over the preceding `window_s` (causal: a
// service has no future poses). On real scene-0523 undoing it (through
// BodyWarps) halves the misregistration of consecutive keyframes' BEVs
// (docs/mapper.md, "Body motion from the ego pose").
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

namespace mapunc::mapping {

/// Pitch (about the ego's y axis) and roll (about its x axis), radians, in
/// the convention of BodyWarps: the cameras' pose against the road is
/// Rx(roll) Ry(pitch) times their calibrated pose.
struct BodyTiltAngles {
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};

class BodyTilt {
 public:
  explicit BodyTilt(double window_s) : window_ns_(static_cast<int64_t>(window_s * 1e9)) {}

  /// One ego orientation (ego -> global) at `stamp_ns`; samples come in time
  /// order (an older one than the last is ignored; a jump back of more than
  /// the window starts over).
  void Add(int64_t stamp_ns, const Eigen::Quaterniond& orientation);
  /// The tilt at `stamp_ns` (the orientation interpolated there, or
  /// extrapolated from the last two samples when it is at most 150 ms newer)
  /// against the mean of the window ending there; none without samples over
  /// at least half the window before it, further past the last one, or when pitch or
  /// roll exceeds 0.015 rad (no suspension rocks that far: a pose glitch, or
  /// a change of slope the window lags behind).
  std::optional<BodyTiltAngles> At(int64_t stamp_ns) const;
  void Reset() { samples_.clear(); }

 private:
  // Per sample: the yaw-free orientation's rotation vector (its x, y parts;
  // z is ~0 once the yaw is taken off).
  std::deque<std::pair<int64_t, Eigen::Vector2d>> samples_;
  int64_t window_ns_;
};

}  // namespace mapunc::mapping
