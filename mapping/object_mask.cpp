#include "mapping/object_mask.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mapunc::mapping {
namespace {

constexpr double kNearPlaneM = 0.05;  // box edges are clipped this far in front of the camera

// The eight corners of a box standing on the ground, in the ego frame.
std::array<Eigen::Vector3d, 8> Corners(const AgentState& a, const Pose2& ego_pose, double margin) {
  const Pose2 box = ego_pose.Inverse().Compose({a.x_m, a.y_m, a.yaw_rad});
  const double hl = 0.5 * a.length_m + margin, hw = 0.5 * a.width_m + margin;
  const double h = a.height_m + margin;
  std::array<Eigen::Vector3d, 8> out;
  int k = 0;
  for (double z : {0.0, h})
    for (const auto& [dx, dy] : {std::pair{hl, hw}, {hl, -hw}, {-hl, -hw}, {-hl, hw}}) {
      const Eigen::Vector2d p = box.ToParent({dx, dy});
      out[k++] = {p.x(), p.y(), z};
    }
  return out;
}

// The image region a box covers in one camera: the convex hull of its edges
// clipped to the space in front of the camera, projected (working-scale pixels).
std::vector<cv::Point> Outline(const CameraCalibration& cam,
                               const std::array<Eigen::Vector3d, 8>& c, double scale) {
  static constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                        {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  std::array<Eigen::Vector3d, 8> p;
  for (int i = 0; i < 8; ++i) p[i] = cam.sensor_to_ego.FromParent(c[i]);
  // Projected coordinates are bounded so that a box reaching behind the camera
  // (its hull then fills the image side it is on) stays in int range.
  const double lim_x = 4.0 * cam.width * scale, lim_y = 4.0 * cam.height * scale;
  std::vector<cv::Point2f> pts;
  auto project = [&](const Eigen::Vector3d& q) {
    const double u = std::clamp((cam.fx * q.x() / q.z() + cam.cx) * scale, -lim_x, 2.0 * lim_x);
    const double v = std::clamp((cam.fy * q.y() / q.z() + cam.cy) * scale, -lim_y, 2.0 * lim_y);
    pts.emplace_back(static_cast<float>(u), static_cast<float>(v));
  };
  for (const auto& e : kEdges) {
    Eigen::Vector3d a = p[e[0]], b = p[e[1]];
    if (a.z() < kNearPlaneM && b.z() < kNearPlaneM) continue;
    if (a.z() < kNearPlaneM) a = a + (b - a) * ((kNearPlaneM - a.z()) / (b.z() - a.z()));
    if (b.z() < kNearPlaneM) b = b + (a - b) * ((kNearPlaneM - b.z()) / (a.z() - b.z()));
    project(a);
    project(b);
  }
  std::vector<cv::Point> hull;
  if (pts.size() < 3) return hull;
  std::vector<cv::Point2f> h;
  cv::convexHull(pts, h);
  for (const auto& q : h) hull.emplace_back(cvRound(q.x), cvRound(q.y));
  return hull;
}

}  // namespace

std::vector<cv::Mat> ObjectMasks(const GroundLookup& lookup, const std::vector<AgentState>& objects,
                                 const Pose2& ego_pose, const ObjectMaskOptions& o, int* masked) {
  const auto& rig = lookup.rig();
  std::vector<cv::Mat> masks(rig.size());
  const double scale = 1.0 / lookup.reduction();
  for (const AgentState& a : objects) {
    if (!(a.length_m > 0.0) || !(a.width_m > 0.0) || !(a.height_m > 0.0)) continue;
    if (!std::isfinite(a.x_m) || !std::isfinite(a.y_m) || !std::isfinite(a.yaw_rad)) continue;
    const Eigen::Vector2d rel = ego_pose.FromParent({a.x_m, a.y_m});
    if (rel.norm() - 0.5 * std::hypot(a.length_m, a.width_m) > o.reach_m) continue;
    const auto corners = Corners(a, ego_pose, o.margin_m);
    bool seen = false;
    for (size_t i = 0; i < rig.size(); ++i) {
      if (rig[i].width <= 0 || rig[i].height <= 0) continue;
      const std::vector<cv::Point> hull = Outline(rig[i], corners, scale);
      if (hull.size() < 3) continue;
      if (masks[i].empty())
        masks[i] = cv::Mat(lookup.Height(static_cast<int>(i)), lookup.Width(static_cast<int>(i)),
                           CV_8UC1, cv::Scalar(0));
      cv::fillConvexPoly(masks[i], hull, cv::Scalar(255));
      seen = true;
    }
    if (masked && seen) ++*masked;
  }
  return masks;
}

}  // namespace mapunc::mapping
