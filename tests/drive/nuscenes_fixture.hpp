// A tiny hand-made dataroot in the nuScenes v1.0 layout, with analytic ego and
// agent motion so tests know the true state at any time. One scene, six
// cameras at 12 Hz (small JPEGs), a lidar at 20 Hz (ego poses only), five
// keyframes at 2 Hz, four instances (car on a circle, pedestrian that appears
// late and leaves early, a bicycle seen once, a barrier), and a straight-road
// map expansion for location "test-town".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace mapunc::testing {

struct FixtureTruth {
  int64_t t0_us = 1'600'000'000'000'000;
  double duration_s = 2.0;  // keyframes at t0, +0.5, ..., +2.0 s
  /// Ego planar state at time t (s after t0): x, y, yaw; velocity vx, vy.
  static Eigen::Vector3d EgoPose(double t);
  static Eigen::Vector2d EgoVelocity(double t);
  /// Car (instance 1): circle of radius 30 m at 8 m/s.
  static Eigen::Vector3d CarPose(double t);
  static Eigen::Vector2d CarVelocity(double t);
};

struct FixtureCounts {
  int scenes = 1;
  int samples = 5;
  int camera_frames = 0;  // all cameras, keyframes and sweeps
  int key_camera_frames = 0;
  int annotations = 0;
  int lidar_frames = 0;
};

/// Writes the fixture under `dataroot` (created), tables under v1.0-fixture/.
FixtureCounts WriteNuScenesFixture(const std::string& dataroot);

/// Writes the straight-road map expansion of the ground-truth tests:
/// a road segment x in [-100, 100], y in [-7, 7]; two lanes (y in [0, 3.5]
/// split at x = 0 into two connected lanes going +x, y in [-3.5, 0] going -x);
/// road divider y = 0; lane divider y = 3.5; a divider bulging out of the
/// range ((-50, 10) -> (0, 20) -> (50, 10)); crossings x in [10, 14] and
/// [28, 32], y in [-7, 7].
void WriteStraightRoadExpansion(const std::string& path);

}  // namespace mapunc::testing
