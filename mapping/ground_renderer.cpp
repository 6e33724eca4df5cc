#include "mapping/ground_renderer.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mapunc::mapping {

cv::Mat RenderCamera(const CameraCalibration& cam, const GroundScene& scene, const Pose2& ego_pose,
                     double noise_sigma, uint64_t seed) {
  // Paint the ground around the ego once (global frame raster).
  const double res = scene.raster_m, ext = scene.extent_m;
  const int n = static_cast<int>(2.0 * ext / res);
  cv::Mat raster(n, n, CV_8UC1, cv::Scalar(scene.ground_gray));
  const double ox = ego_pose.x - ext, oy = ego_pose.y - ext;
  for (const auto& poly : scene.polygons) {
    std::vector<cv::Point> pts;
    for (const auto& p : poly.points)
      pts.emplace_back(static_cast<int>(std::lround((p.x() - ox) / res)),
                       static_cast<int>(std::lround((p.y() - oy) / res)));
    cv::fillPoly(raster, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(poly.gray),
                 cv::LINE_8);
  }
  cv::Mat img(cam.height, cam.width, CV_8UC1, cv::Scalar(scene.sky_gray));
  const Eigen::Matrix3d r = cam.sensor_to_ego.rotation.toRotationMatrix();
  const Eigen::Vector3d t = cam.sensor_to_ego.translation;
  const double c = std::cos(ego_pose.yaw), s = std::sin(ego_pose.yaw);
  for (int v = 0; v < cam.height; ++v) {
    uint8_t* row = img.ptr<uint8_t>(v);
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d d =
          r * Eigen::Vector3d((u + 0.5 - cam.cx) / cam.fx, (v + 0.5 - cam.cy) / cam.fy, 1.0);
      if (d.z() >= -1e-6) continue;
      const double k = -t.z() / d.z();
      const double ex = t.x() + k * d.x(), ey = t.y() + k * d.y();
      const double gx = ego_pose.x + c * ex - s * ey, gy = ego_pose.y + s * ex + c * ey;
      const int ix = static_cast<int>((gx - ox) / res), iy = static_cast<int>((gy - oy) / res);
      if (ix < 0 || iy < 0 || ix >= n || iy >= n) {
        row[u] = scene.ground_gray;
        continue;
      }
      row[u] = raster.at<uint8_t>(iy, ix);
    }
  }
  if (noise_sigma > 0) {
    cv::RNG rng(seed);
    cv::Mat noise(img.size(), CV_16SC1);
    rng.fill(noise, cv::RNG::NORMAL, 0, noise_sigma);
    cv::Mat f;
    img.convertTo(f, CV_16SC1);
    f += noise;
    f.convertTo(img, CV_8UC1);
  }
  cv::Mat bgr;
  cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

std::vector<CameraCalibration> NuScenesRig() {
  struct Row {
    const char* ch;
    double tx, ty, tz, qw, qx, qy, qz, f, cx, cy;
  };
  static const Row rows[6] = {
      {"CAM_FRONT", 1.7008, 0.0159, 1.5110, 0.499802, -0.503032, 0.499780, -0.497371, 1266.417,
       816.267, 491.507},
      {"CAM_FRONT_RIGHT", 1.5508, -0.4934, 1.4957, 0.206035, -0.202694, 0.682451, -0.671361,
       1260.847, 807.968, 495.334},
      {"CAM_FRONT_LEFT", 1.5239, 0.4946, 1.5093, 0.675727, -0.673627, 0.212140, -0.211228, 1272.598,
       826.615, 479.752},
      {"CAM_BACK", 0.0283, 0.0035, 1.5791, 0.503787, -0.497402, -0.494185, 0.504550, 809.221,
       829.220, 481.778},
      {"CAM_BACK_LEFT", 1.0357, 0.4848, 1.5910, 0.692419, -0.703162, -0.116483, 0.112033, 1256.741,
       792.113, 492.776},
      {"CAM_BACK_RIGHT", 1.0149, -0.4806, 1.5624, 0.122810, -0.132401, -0.700431, 0.690496,
       1259.514, 807.253, 501.196},
  };
  std::vector<CameraCalibration> rig;
  for (const Row& r : rows) {
    CameraCalibration c;
    c.channel = r.ch;
    c.width = 1600;
    c.height = 900;
    c.fx = c.fy = r.f;
    c.cx = r.cx;
    c.cy = r.cy;
    c.sensor_to_ego.translation = Eigen::Vector3d(r.tx, r.ty, r.tz);
    c.sensor_to_ego.rotation = Eigen::Quaterniond(r.qw, r.qx, r.qy, r.qz).normalized();
    rig.push_back(c);
  }
  return rig;
}

GroundPolygon Stripe(const Eigen::Vector2d& c, const Eigen::Vector2d& dir, double length,
                     double width, uint8_t gray) {
  const Eigen::Vector2d u = dir.normalized();
  const Eigen::Vector2d v(-u.y(), u.x());
  GroundPolygon p;
  p.gray = gray;
  const double hl = length / 2, hw = width / 2;
  p.points = {c - hl * u - hw * v, c + hl * u - hw * v, c + hl * u + hw * v, c - hl * u + hw * v};
  return p;
}

GroundScene StraightRoad(double half_width, const std::vector<double>& divider_y, bool crossing,
                         double crossing_x) {
  GroundScene s;
  s.ground_gray = 60;  // asphalt
  const double far = 200.0;
  // Sidewalks beyond the kerbs, grass further out.
  s.polygons.push_back({{{-far, half_width}, {far, half_width}, {far, far}, {-far, far}}, 150});
  s.polygons.push_back({{{-far, -far}, {far, -far}, {far, -half_width}, {-far, -half_width}}, 150});
  s.polygons.push_back(
      {{{-far, half_width + 4}, {far, half_width + 4}, {far, far}, {-far, far}}, 105});
  s.polygons.push_back(
      {{{-far, -far}, {far, -far}, {far, -half_width - 4}, {-far, -half_width - 4}}, 105});
  for (double y : divider_y)
    for (double x = -far; x < far; x += 6.0) {
      if (crossing && x + 3.0 > crossing_x - 2.5 && x < crossing_x + 2.5) continue;
      s.polygons.push_back(Stripe({x + 1.5, y}, {1, 0}, 3.0, 0.15, 220));
    }
  if (crossing) {
    for (double y = -half_width + 0.5; y < half_width - 0.4; y += 1.0)
      s.polygons.push_back(Stripe({crossing_x, y}, {1, 0}, 3.0, 0.5, 225));
  }
  return s;
}

}  // namespace mapunc::mapping
