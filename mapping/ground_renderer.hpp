// A tiny flat-ground renderer: paints ground polygons (global frame) and
// renders what each calibrated pinhole camera sees of them from an ego pose.
// It gives tests hand-checkable imagery and lets the benchmark run without a
// generated drive; it is not the drive generator (synth/).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "common/camera_model.hpp"
#include "common/geometry.hpp"
#include "common/nuscenes_rig.hpp"

namespace mapunc::mapping {

struct GroundPolygon {
  std::vector<Eigen::Vector2d> points;  // global frame, metres
  uint8_t gray = 255;
};

struct GroundScene {
  uint8_t ground_gray = 60;             // outside every polygon
  uint8_t sky_gray = 170;               // above the horizon
  std::vector<GroundPolygon> polygons;  // painted in order (later on top)
  double raster_m = 0.03;               // painting resolution
  double extent_m = 45.0;               // painted square half-size around the ego
};

/// Renders camera `cam` (BGR, calibration size) from the ego at `ego_pose`;
/// Gaussian noise of `noise_sigma` grey levels (seeded) when positive.
cv::Mat RenderCamera(const CameraCalibration& cam, const GroundScene& scene, const Pose2& ego_pose,
                     double noise_sigma = 0.0, uint64_t seed = 1);

using mapunc::NuScenesRig;  // the rig the scenes are rendered with (common/nuscenes_rig.hpp)

/// Rectangle of length `length` along `dir` (unit) and width `width`, centred at `c`.
GroundPolygon Stripe(const Eigen::Vector2d& c, const Eigen::Vector2d& dir, double length,
                     double width, uint8_t gray);

/// A straight road along the global x axis: asphalt between y = -half_width
/// and +half_width, kerb/sidewalk beyond, dashed dividers at the given lateral
/// offsets and optionally a zebra crossing at x = crossing_x.
GroundScene StraightRoad(double half_width, const std::vector<double>& divider_y, bool crossing,
                         double crossing_x);

}  // namespace mapunc::mapping
