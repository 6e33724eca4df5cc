// Calibrated pinhole camera (nuScenes images are undistorted).
// Camera frame: x right, y down, z forward (as in nuScenes calibrated_sensor).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/geometry.hpp"

namespace mapunc {

struct CameraCalibration {
  std::string channel;  // e.g. "CAM_FRONT"
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  Pose3 sensor_to_ego;  // camera pose in the ego frame

  /// Projects a point in the ego frame to pixel coordinates; empty when the
  /// point is behind the camera (depth <= min_depth_m).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_ego,
                                         double min_depth_m = 0.1) const {
    const Eigen::Vector3d p = sensor_to_ego.FromParent(p_ego);
    if (p.z() <= min_depth_m) return std::nullopt;
    return Eigen::Vector2d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
  }
  /// Unit ray direction (in the ego frame) through a pixel.
  Eigen::Vector3d RayEgo(const Eigen::Vector2d& px) const {
    const Eigen::Vector3d d((px.x() - cx) / fx, (px.y() - cy) / fy, 1.0);
    return (sensor_to_ego.rotation * d).normalized();
  }
  bool InImage(const Eigen::Vector2d& px) const {
    return px.x() >= 0 && px.y() >= 0 && px.x() < width && px.y() < height;
  }
};

/// Whether two rigs list the same cameras with the same calibration, exactly
/// (a re-sent rig is the same; any change is a new one).
inline bool SameRig(const std::vector<CameraCalibration>& a,
                    const std::vector<CameraCalibration>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto &x = a[i], &y = b[i];
    if (x.channel != y.channel || x.width != y.width || x.height != y.height || x.fx != y.fx ||
        x.fy != y.fy || x.cx != y.cx || x.cy != y.cy ||
        x.sensor_to_ego.translation != y.sensor_to_ego.translation ||
        x.sensor_to_ego.rotation.coeffs() != y.sensor_to_ego.rotation.coeffs())
      return false;
  }
  return true;
}

/// The nuScenes camera channels, in the order the rig table lists them.
constexpr int kNumCameras = 6;
inline const char* const kCameraChannels[kNumCameras] = {"CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_FRONT_LEFT",
                                               "CAM_BACK",  "CAM_BACK_LEFT",   "CAM_BACK_RIGHT"};

}  // namespace mapunc
