#include "mapping/ground_lookup.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace mapunc::mapping {
namespace {

// Ground hit of the ray through `px` for a camera at `t` with rotation `q`.
bool Intersect(const CameraCalibration& cam, const Eigen::Quaterniond& q, const Eigen::Vector3d& t,
               const Eigen::Vector2d& px, Eigen::Vector2d* g) {
  const Eigen::Vector3d d =
      q * Eigen::Vector3d((px.x() - cam.cx) / cam.fx, (px.y() - cam.cy) / cam.fy, 1.0);
  if (d.z() >= -1e-9) return false;  // ray does not descend to the ground
  const double s = -t.z() / d.z();
  if (s <= 0) return false;
  *g = (t + s * d).head<2>();
  return true;
}

void StoreCov(const Eigen::Matrix2d& m, float out[3]) {
  out[0] = static_cast<float>(m(0, 0));
  out[1] = static_cast<float>(m(0, 1));
  out[2] = static_cast<float>(m(1, 1));
}

}  // namespace

bool GroundLookup::GroundIntersection(const CameraCalibration& cam, const Eigen::Vector2d& px,
                                      Eigen::Vector2d* ground) {
  return Intersect(cam, cam.sensor_to_ego.rotation, cam.sensor_to_ego.translation, px, ground);
}

Eigen::Matrix2d GroundLookup::GroundJacobian(const CameraCalibration& cam,
                                             const Eigen::Vector2d& g) {
  const Eigen::Matrix3d rt = cam.sensor_to_ego.rotation.conjugate().toRotationMatrix();
  const Eigen::Vector3d p = cam.sensor_to_ego.FromParent(Eigen::Vector3d(g.x(), g.y(), 0.0));
  Eigen::Matrix<double, 2, 3> a;
  a << cam.fx / p.z(), 0.0, -cam.fx * p.x() / (p.z() * p.z()), 0.0, cam.fy / p.z(),
      -cam.fy * p.y() / (p.z() * p.z());
  return a * rt.leftCols<2>();
}

GroundLookup::GroundLookup(const std::vector<CameraCalibration>& rig, const BevGrid& grid,
                           const BevOptions& bev, const UncertaintyOptions& unc) {
  Rebuild(rig, grid, bev, unc);
}

void GroundLookup::Rebuild(const std::vector<CameraCalibration>& rig, const BevGrid& grid,
                           const BevOptions& bev, const UncertaintyOptions& unc) {
  rig_ = rig;
  grid_ = grid;
  reduction_ = bev.decode_reduction;
  // assign() keeps the storage of a lookup of the same size.
  cells_.assign(grid_.size(), CellGeometry{});
  camera_pixels_.resize(rig_.size());
  for (std::vector<int32_t>& pixels : camera_pixels_) pixels.assign(grid_.size(), -1);
  struct Candidate {
    int cam;
    double gsd;
    Eigen::Vector2d px;
    Eigen::Matrix2d cov;
  };
  // Pixels that show the vehicle itself see no ground.
  std::vector<double> body_row;
  for (const CameraCalibration& cam : rig_)
    body_row.push_back(bev.OwnBodyFromRow(cam.channel) * cam.height);
  for (int r = 0; r < grid_.rows; ++r) {
    for (int c = 0; c < grid_.cols; ++c) {
      const Eigen::Vector2d g = grid_.CellCentre(r, c);
      Candidate best{-1, 1e9, {}, {}}, second{-1, 1e9, {}, {}};
      for (int i = 0; i < static_cast<int>(rig_.size()); ++i) {
        const CameraCalibration& cam = rig_[i];

        const Eigen::Vector3d p = cam.sensor_to_ego.FromParent(Eigen::Vector3d(g.x(), g.y(), 0));
        if (p.z() <= bev.min_depth_m) continue;
        const auto px = cam.Project(Eigen::Vector3d(g.x(), g.y(), 0.0), bev.min_depth_m);
        if (!px || !cam.InImage(*px) || px->y() >= body_row[i]) continue;
        const Eigen::Matrix2d j = GroundJacobian(cam, g);
        const Eigen::Matrix2d jtj = j.transpose() * j;
        if (std::abs(jtj.determinant()) < 1e-18) continue;
        const Eigen::Matrix2d cov = jtj.inverse();
        const double gsd =
            std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvalues().maxCoeff());
        if (gsd > bev.max_gsd_m) continue;
        {
          const int wr = Width(i), hr = Height(i);
          const int u = std::clamp(static_cast<int>(px->x() / reduction_), 0, wr - 1);
          const int vv = std::clamp(static_cast<int>(px->y() / reduction_), 0, hr - 1);
          camera_pixels_[i][r * grid_.cols + c] = vv * wr + u;
        }
        Candidate cand{i, gsd, *px, cov};
        if (gsd < best.gsd) {
          second = best;
          best = cand;
        } else if (gsd < second.gsd) {
          second = cand;
        }
      }
      if (best.cam < 0) continue;
      CellGeometry& cell = cells_[r * grid_.cols + c];
      auto view = [&](const Candidate& k, double w) {
        CellView v;
        v.camera = static_cast<int8_t>(k.cam);
        const int wr = Width(k.cam), hr = Height(k.cam);
        const int u = std::clamp(static_cast<int>(k.px.x() / reduction_), 0, wr - 1);
        const int vv = std::clamp(static_cast<int>(k.px.y() / reduction_), 0, hr - 1);
        v.pixel = vv * wr + u;
        v.weight = static_cast<float>(w);
        return v;
      };
      // Blend overlapping views by their information (1 / GSD^2).
      double w1 = 1.0, w2 = 0.0;
      if (second.cam >= 0) {
        const double i1 = 1.0 / (best.gsd * best.gsd), i2 = 1.0 / (second.gsd * second.gsd);
        w1 = i1 / (i1 + i2);
        w2 = i2 / (i1 + i2);
      }
      cell.best = view(best, w1);
      if (second.cam >= 0) cell.second = view(second, w2);
      cell.gsd_m = static_cast<float>(best.gsd);
      StoreCov(best.cov, cell.pix_cov);
      const CameraCalibration& cam = rig_[best.cam];
      cell.range_m = static_cast<float>((g - cam.sensor_to_ego.translation.head<2>()).norm());

      // Pose uncertainty: move the camera, keep the pixel, see where the ray lands.
      const double d = 1e-3;
      const Eigen::Quaterniond q = cam.sensor_to_ego.rotation;
      const Eigen::Vector3d t = cam.sensor_to_ego.translation;
      Eigen::Matrix2d pose = Eigen::Matrix2d::Zero();
      Eigen::Vector2d g0, g1;
      if (Intersect(cam, q, t, best.px, &g0)) {
        const Eigen::Quaterniond tilt =
            q * Eigen::Quaterniond(Eigen::AngleAxisd(d, Eigen::Vector3d::UnitX()));
        const Eigen::Quaterniond yaw =
            Eigen::Quaterniond(Eigen::AngleAxisd(d, Eigen::Vector3d::UnitZ())) * q;
        if (Intersect(cam, tilt, t, best.px, &g1)) {
          const Eigen::Vector2d jd = (g1 - g0) / d;
          pose += unc.pitch_sigma_rad * unc.pitch_sigma_rad * jd * jd.transpose();
        }
        if (Intersect(cam, yaw, t, best.px, &g1)) {
          const Eigen::Vector2d jd = (g1 - g0) / d;
          pose += unc.yaw_sigma_rad * unc.yaw_sigma_rad * jd * jd.transpose();
        }
        if (Intersect(cam, q, t + Eigen::Vector3d(0, 0, d), best.px, &g1)) {
          const Eigen::Vector2d jd = (g1 - g0) / d;
          pose += unc.height_sigma_m * unc.height_sigma_m * jd * jd.transpose();
        }
      }
      StoreCov(pose, cell.pose_cov);
    }
  }
}

bool GroundLookup::SameRig(const std::vector<CameraCalibration>& rig) const {
  if (rig.size() != rig_.size()) return false;
  for (size_t i = 0; i < rig.size(); ++i) {
    const auto& a = rig[i];
    const auto& b = rig_[i];
    if (a.channel != b.channel || a.width != b.width || a.height != b.height || a.fx != b.fx ||
        a.fy != b.fy || a.cx != b.cx || a.cy != b.cy ||
        (a.sensor_to_ego.translation - b.sensor_to_ego.translation).norm() > 1e-9 ||
        a.sensor_to_ego.rotation.angularDistance(b.sensor_to_ego.rotation) > 1e-9)
      return false;
  }
  return true;
}

}  // namespace mapunc::mapping
