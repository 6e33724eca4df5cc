// Small rigid-body helpers shared by every core library.
// Frames: ego x forward, y left, z up; yaw counter-clockwise from +x.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace mapunc {

constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi].
inline double WrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

/// Yaw (rotation about +z) of a quaternion, as nuScenes defines heading.
inline double YawOf(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

inline Eigen::Quaterniond QuatFromYaw(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

/// A planar pose: position and heading of a frame in its parent frame.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  /// Maps a point given in this frame into the parent frame.
  Eigen::Vector2d ToParent(const Eigen::Vector2d& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }
  /// Maps a point given in the parent frame into this frame.
  Eigen::Vector2d FromParent(const Eigen::Vector2d& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double dx = p.x() - x, dy = p.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  /// This pose composed with a child pose (child expressed in this frame).
  Pose2 Compose(const Pose2& child) const {
    const Eigen::Vector2d p = ToParent({child.x, child.y});
    return {p.x(), p.y(), WrapAngle(yaw + child.yaw)};
  }
  Pose2 Inverse() const {
    const Eigen::Vector2d p = FromParent({0.0, 0.0});
    return {p.x(), p.y(), WrapAngle(-yaw)};
  }
};

/// A 3D pose (translation + rotation) of a frame in its parent frame.
struct Pose3 {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();

  Eigen::Vector3d ToParent(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  Eigen::Vector3d FromParent(const Eigen::Vector3d& p) const {
    return rotation.conjugate() * (p - translation);
  }
  Pose2 Planar() const { return {translation.x(), translation.y(), YawOf(rotation)}; }
};

}  // namespace mapunc
