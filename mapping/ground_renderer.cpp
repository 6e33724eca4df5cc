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
