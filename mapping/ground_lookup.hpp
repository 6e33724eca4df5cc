// Precomputed ground-plane lookup for one camera rig: for every BEV cell,
// which camera(s) see its centre on the ground plane (z = 0 in the ego frame),
// at which pixel, and how finely (ground sampling distance, GSD), plus the
// ground covariance that pixel noise and camera pose uncertainty induce there.
//
// Geometry: a ground point X = (x, y, 0) maps to camera coordinates
// p = R^T (X - t) and to the pixel u = (fx p_x / p_z + cx, fy p_y / p_z + cy).
// J = du/dX (2x2) is the pixel-per-metre Jacobian; a pixel error with
// covariance s^2 I maps to the ground covariance s^2 (J^T J)^-1, and the GSD is
// the square root of its largest eigenvalue for s = 1 px (metres per pixel
// along the worst axis; ~ d^2 / (h f) along the viewing ray for a camera at
// height h and ground distance d). Pose errors (camera tilt about its own x
// axis, yaw about the ego z axis, height) move the ground intersection of the
// fixed pixel ray; their covariance is propagated by finite differences.
#pragma once

#include <cstdint>
#include <vector>

#include "common/camera_model.hpp"
#include "mapping/bev_grid.hpp"
#include "mapping/mapper_options.hpp"

namespace mapunc::mapping {

/// Per-cell view of one camera.
struct CellView {
  int8_t camera = -1;   // index into the rig; -1: none
  int32_t pixel = 0;    // row-major index into the camera's image at the working scale
  float weight = 0.0f;  // blending weight (the views of one cell sum to 1)
};

struct CellGeometry {
  CellView best;       // finest view
  CellView second;     // second-finest view in overlaps (weight 0 when none)
  float gsd_m = 0.0f;  // metres per full-resolution pixel of the best view, worst axis
  // Ground covariance (xx, xy, yy) in m^2 of the best view from a 1-px (full
  // resolution) pixel error, and from the configured pose uncertainty.
  float pix_cov[3] = {0, 0, 0};
  float pose_cov[3] = {0, 0, 0};
  float range_m = 0.0f;  // ground distance from the best camera
};

class GroundLookup {
 public:
  /// Builds the lookup for `rig` (any number of cameras) over `grid`;
  /// images will be sampled at 1/reduction of the calibrated size.
  GroundLookup(const std::vector<CameraCalibration>& rig, const BevGrid& grid,
               const BevOptions& bev, const UncertaintyOptions& unc);
  /// Builds it again for another rig in the same storage (for the same grid and number of
  /// cameras, no memory is allocated: the mapper rebuilds one for each partial camera set).
  void Rebuild(const std::vector<CameraCalibration>& rig, const BevGrid& grid,
               const BevOptions& bev, const UncertaintyOptions& unc);

  const BevGrid& grid() const { return grid_; }
  const std::vector<CameraCalibration>& rig() const { return rig_; }
  int reduction() const { return reduction_; }
  /// Working-scale image size of camera i.
  int Width(int i) const { return (rig_[i].width + reduction_ - 1) / reduction_; }
  int Height(int i) const { return (rig_[i].height + reduction_ - 1) / reduction_; }
  const CellGeometry& Cell(int r, int c) const { return cells_[r * grid_.cols + c]; }
  const std::vector<CellGeometry>& cells() const { return cells_; }
  /// Working-scale pixel index of cell `cell` in camera `cam`, -1 when that
  /// camera does not see it (used for ego-motion compensation).
  int32_t PixelOf(int cam, int cell) const { return camera_pixels_[cam][cell]; }
  /// True when the rig (channels, intrinsics, extrinsics) equals this lookup's.
  bool SameRig(const std::vector<CameraCalibration>& rig) const;

  /// Ground point of the pixel ray (full-resolution pixel) of camera `cam`;
  /// false when the ray does not hit the ground in front of the camera.
  static bool GroundIntersection(const CameraCalibration& cam, const Eigen::Vector2d& px,
                                 Eigen::Vector2d* ground);
  /// Pixel-per-metre Jacobian of the ground projection at an ego ground point.
  static Eigen::Matrix2d GroundJacobian(const CameraCalibration& cam, const Eigen::Vector2d& g);

 private:
  std::vector<CameraCalibration> rig_;
  BevGrid grid_;
  int reduction_ = 1;
  std::vector<CellGeometry> cells_;
  std::vector<std::vector<int32_t>> camera_pixels_;  // per camera, per cell
};

}  // namespace mapunc::mapping
