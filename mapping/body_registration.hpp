// The body's pitch and roll per frame, from the ground itself. The ego's body
// moves on its suspension (0.0037 / 0.0034 rad on real nuScenes poses) and
// the cameras with it, while the calibration the BEV is projected with does
// not: ground 20 m away lands ~1 m off along the viewing rays, differently
// each frame, and the BEV memory fuses those frames (docs/mapper.md, "Body
// motion"). A body rotation moves each camera's image by a homography, K R
// K^-1 with R the rotation in that camera's axes (the ground's depth plays no
// part; the cameras' lever arm about the axle moves it by millimetres), so
// the body's pitch and roll are two numbers per frame. They are found by
// aligning the frame's ground with the remembered ground, and undone when
// the BEV is sampled.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "common/camera_model.hpp"
#include "mapping/ground_lookup.hpp"

namespace mapunc::mapping {

/// Per camera of `rig`: where what the camera sees at a pixel at rest is seen
/// when the body is pitched (about the ego's y axis, positive nose down) and
/// rolled (about its x axis) by the given angles, as a homography on
/// full-resolution pixels.
std::vector<Eigen::Matrix3d> BodyWarps(const std::vector<CameraCalibration>& rig, double pitch_rad,
                                       double roll_rad);

struct BodyRegistrationOptions {
  double max_rad = 0.012;      // searched within +-this (3 sigma of real body motion)
  int max_cells = 6000;        // cells compared (the textured ones, evenly thinned)
  double min_gradient = 12.0;  // a cell is textured where the memory's gradient is this (grey/cell)
};

struct BodyEstimate {
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  int cells = 0;       // cells compared
  bool found = false;  // false: too few textured cells, or nothing better than no rotation
};

/// The body rotation under which the working-scale `images` (index = rig
/// camera, as sampled through `lookup`) best match the remembered ground
/// (`memory_gray`, valid where `memory_known`; ego grid of this frame):
/// a pattern search on the truncated squared grey-level difference.
BodyEstimate EstimateBodyRotation(const GroundLookup& lookup, const std::vector<cv::Mat>& images,
                                  const cv::Mat& memory_gray, const cv::Mat& memory_known,
                                  const BodyRegistrationOptions& options);

/// Where a camera at rest would see working-scale pixel `pixel` (row-major
/// index in an image `width` wide, 1 / `reduction` of the calibrated size),
/// seen through `warp`: working-scale coordinates with pixel k covering [k,
/// k + 1) (so its centre is k + 0.5). False behind the camera.
inline bool WarpedPoint(const Eigen::Matrix3d& warp, int32_t pixel, int width, int reduction,
                        double* u, double* v) {
  const double r = reduction;
  const Eigen::Vector3d q =
      warp * Eigen::Vector3d((pixel % width + 0.5) * r, (pixel / width + 0.5) * r, 1.0);
  if (q.z() <= 0.0) return false;
  *u = q.x() / q.z() / r;
  *v = q.y() / q.z() / r;
  return true;
}

/// The working-scale pixel index `pixel` is seen at through `warp`
/// (WarpedPoint); -1 outside the `width` x `height` image.
inline int32_t WarpedPixel(const Eigen::Matrix3d& warp, int32_t pixel, int width, int height,
                           int reduction) {
  double u = 0.0, v = 0.0;
  if (!WarpedPoint(warp, pixel, width, reduction, &u, &v)) return -1;
  if (u < 0.0 || v < 0.0 || u >= width || v >= height) return -1;
  return static_cast<int32_t>(v) * width + static_cast<int32_t>(u);
}

}  // namespace mapunc::mapping
