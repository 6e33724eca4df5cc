#include "mapping/object_mask.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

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

// Sutherland-Hodgman: the part of a convex polygon inside the rectangle [x0, x1] x [y0, y1].
// Clipping before rounding keeps the shape exact; clamping each coordinate on its own (as a
// first version did) bent the hull of a box reaching behind a camera away from pixels it covers.
std::vector<cv::Point2d> ClipToRect(std::vector<cv::Point2d> poly, double x0, double y0, double x1,
                                    double y1) {
  auto clip = [&poly](auto inside, auto cross) {
    std::vector<cv::Point2d> out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const cv::Point2d& a = poly[i];
      const cv::Point2d& b = poly[(i + 1) % poly.size()];
      if (inside(a)) out.push_back(a);
      if (inside(a) != inside(b)) out.push_back(cross(a, b));
    }
    poly = std::move(out);
  };
  auto at_x = [](double x) {
    return [x](const cv::Point2d& a, const cv::Point2d& b) {
      return cv::Point2d(x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x));
    };
  };
  auto at_y = [](double y) {
    return [y](const cv::Point2d& a, const cv::Point2d& b) {
      return cv::Point2d(a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y), y);
    };
  };
  clip([x0](const cv::Point2d& q) { return q.x >= x0; }, at_x(x0));
  clip([x1](const cv::Point2d& q) { return q.x <= x1; }, at_x(x1));
  clip([y0](const cv::Point2d& q) { return q.y >= y0; }, at_y(y0));
  clip([y1](const cv::Point2d& q) { return q.y <= y1; }, at_y(y1));
  return poly;
}

// The image region a box covers in one camera: the convex hull of its edges
// clipped to the space in front of the camera, projected (working-scale pixels)
// and clipped to the image.
std::vector<cv::Point> Outline(const CameraCalibration& cam,
                               const std::array<Eigen::Vector3d, 8>& c, double scale) {
  static constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                        {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  std::array<Eigen::Vector3d, 8> p;
  for (int i = 0; i < 8; ++i) p[i] = cam.sensor_to_ego.FromParent(c[i]);
  std::vector<cv::Point2f> pts;  // convexHull takes float points; the clip below is exact
  auto project = [&](const Eigen::Vector3d& q) {
    pts.emplace_back(static_cast<float>((cam.fx * q.x() / q.z() + cam.cx) * scale),
                     static_cast<float>((cam.fy * q.y() / q.z() + cam.cy) * scale));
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
  const double w = cam.width * scale, ht = cam.height * scale;
  for (const auto& q : ClipToRect({h.begin(), h.end()}, -1.0, -1.0, w + 1.0, ht + 1.0))
    hull.emplace_back(cvRound(q.x), cvRound(q.y));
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
