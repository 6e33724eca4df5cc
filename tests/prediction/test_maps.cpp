#include "tests/prediction/test_maps.hpp"

#include <cmath>

namespace mapunc::prediction::testing {

MapElement Line(uint32_t id, MapClass cls, const std::vector<Eigen::Vector2d>& pts, double b_x,
                double b_y, int n) {
  MapElement e;
  e.id = id;
  e.class_probs.fill(0.0);
  e.class_probs[static_cast<int>(cls)] = 1.0;
  e.score = 1.0;
  // Resample the polyline evenly to n vertices.
  std::vector<double> s(pts.size(), 0.0);
  for (size_t k = 1; k < pts.size(); ++k) s[k] = s[k - 1] + (pts[k] - pts[k - 1]).norm();
  for (int i = 0; i < n; ++i) {
    const double target = s.back() * i / std::max(1, n - 1);
    size_t k = 0;
    while (k + 2 < pts.size() && s[k + 1] < target) ++k;
    const double len = s[k + 1] - s[k];
    const double w = len > 0.0 ? (target - s[k]) / len : 0.0;
    const Eigen::Vector2d p = pts[k] + w * (pts[k + 1] - pts[k]);
    e.vertices.push_back({p.x(), p.y(), b_x, b_y});
  }
  return e;
}

VectorMap MakeMap(std::vector<MapElement> elements, Pose2 ego_pose) {
  VectorMap m;
  m.stamp_ns = 1'000'000'000;
  m.ego_pose = ego_pose;
  m.elements = std::move(elements);
  return m;
}

AgentTrack StraightTrack(uint32_t id, AgentClass cls, double x, double y, double yaw, double speed,
                         int steps, double step_s) {
  AgentTrack t;
  t.id = id;
  t.cls = cls;
  t.length_m = 4.5;
  t.width_m = 1.9;
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (int k = steps - 1; k >= 0; --k) {
    const double back = k * step_s * speed;
    t.history.push_back({x - c * back, y - s * back, yaw, c * speed, s * speed});
  }
  return t;
}

}  // namespace mapunc::prediction::testing
