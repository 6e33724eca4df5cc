#include "synth/visibility.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::synth {
namespace {

/// Does the segment a->b pass through the box? (slab test in the box frame)
bool SegmentHitsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const OccluderBox& box) {
  const Eigen::Vector2d la = box.pose.FromParent({a.x(), a.y()});
  const Eigen::Vector2d lb = box.pose.FromParent({b.x(), b.y()});
  const double p0[3] = {la.x(), la.y(), a.z()};
  const double p1[3] = {lb.x(), lb.y(), b.z()};
  const double lo[3] = {-box.half_l, -box.half_w, 0.0};
  const double hi[3] = {box.half_l, box.half_w, box.height};
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double d = p1[k] - p0[k];
    if (std::abs(d) < 1e-12) {
      if (p0[k] < lo[k] || p0[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - p0[k]) / d, tb = (hi[k] - p0[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return t1 > 1e-6 && t0 < 1.0 - 1e-6;
}

}  // namespace

double VisibleFraction(int target, const std::vector<OccluderBox>& boxes, const Pose2& ego,
                       const std::vector<CameraCalibration>& rig) {
  const OccluderBox& t = boxes[target];
  // Points just outside the four side faces at three heights.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>> pts;  // point, outward normal (global)
  const double eps = 0.02;
  for (double z : {0.3, 0.6, 0.9}) {
    for (double u : {-0.6, 0.0, 0.6}) {
      const Eigen::Vector2d local[4] = {{t.half_l + eps, u * t.half_w},
                                        {-t.half_l - eps, u * t.half_w},
                                        {u * t.half_l, t.half_w + eps},
                                        {u * t.half_l, -t.half_w - eps}};
      const Eigen::Vector2d nl[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (int f = 0; f < 4; ++f) {
        const Eigen::Vector2d g = t.pose.ToParent(local[f]);
        const Eigen::Vector2d n = Pose2{0, 0, t.pose.yaw}.ToParent(nl[f]);
        pts.push_back({Eigen::Vector3d(g.x(), g.y(), z * t.height), n});
      }
    }
  }
  int facing = 0, seen = 0;
  for (const auto& [p, n] : pts) {
    // The first camera that has the point in its image.
    const Eigen::Vector2d pe = ego.FromParent({p.x(), p.y()});
    const Eigen::Vector3d p_ego(pe.x(), pe.y(), p.z());
    for (const auto& cam : rig) {
      const auto px = cam.Project(p_ego, 0.5);
      if (!px || !cam.InImage(*px)) continue;
      const Eigen::Vector3d c_ego = cam.sensor_to_ego.translation;
      const Eigen::Vector2d cg = ego.ToParent({c_ego.x(), c_ego.y()});
      const Eigen::Vector3d c(cg.x(), cg.y(), c_ego.z());
      if (n.dot(Eigen::Vector2d(c.x() - p.x(), c.y() - p.y())) <= 0.0) break;  // faces away
      ++facing;
      bool hidden = false;
      for (size_t j = 0; j < boxes.size() && !hidden; ++j) {
        if (static_cast<int>(j) == target) continue;
        const Eigen::Vector2d d(boxes[j].pose.x - p.x(), boxes[j].pose.y - p.y());
        if (d.norm() > (c.head<2>() - p.head<2>()).norm() + boxes[j].half_l + boxes[j].half_w)
          continue;
        hidden = SegmentHitsBox(c, p, boxes[j]);
      }
      if (!hidden) ++seen;
      break;
    }
  }
  return facing == 0 ? 0.0 : static_cast<double>(seen) / facing;
}

const char* VisibilityToken(double f) {
  if (f < 0.4) return "1";
  if (f < 0.6) return "2";
  if (f < 0.8) return "3";
  return "4";
}

}  // namespace mapunc::synth
