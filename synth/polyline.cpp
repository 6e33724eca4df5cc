// Dense polyline helpers used by the world, the traffic model and the writers.
#include <algorithm>
#include <cmath>

#include "synth/road_world.hpp"

namespace mapunc::synth {

Pose2 PolylinePose(const std::vector<Vec2>& line, double s) {
  if (line.empty()) return {};
  if (line.size() == 1) return {line[0].x(), line[0].y(), 0.0};
  s = std::max(0.0, s);
  double acc = 0.0;
  for (size_t i = 1; i < line.size(); ++i) {
    const Vec2 d = line[i] - line[i - 1];
    const double len = d.norm();
    if (acc + len >= s || i + 1 == line.size()) {
      const double f = len > 1e-9 ? std::min(1.0, (s - acc) / len) : 0.0;
      const Vec2 p = line[i - 1] + f * d;
      // Heading blends towards the next segment's direction near the vertex so
      // that boxes following a dense curve turn smoothly instead of in steps.
      double yaw = std::atan2(d.y(), d.x());
      if (i + 1 < line.size() && f > 0.5) {
        const Vec2 d2 = line[i + 1] - line[i];
        const double yaw2 = std::atan2(d2.y(), d2.x());
        yaw += (f - 0.5) * WrapAngle(yaw2 - yaw);
      } else if (i > 1 && f < 0.5) {
        const Vec2 d0 = line[i - 1] - line[i - 2];
        const double yaw0 = std::atan2(d0.y(), d0.x());
        yaw += (0.5 - f) * WrapAngle(yaw0 - yaw);
      }
      return {p.x(), p.y(), WrapAngle(yaw)};
    }
    acc += len;
  }
  return {line.back().x(), line.back().y(), 0.0};
}

std::vector<Vec2> OffsetPolyline(const std::vector<Vec2>& line, double offset) {
  std::vector<Vec2> out;
  out.reserve(line.size());
  for (size_t i = 0; i < line.size(); ++i) {
    Vec2 d;
    if (line.size() < 2) {
      d = Vec2(1, 0);
    } else if (i == 0) {
      d = line[1] - line[0];
    } else if (i + 1 == line.size()) {
      d = line[i] - line[i - 1];
    } else {
      d = (line[i] - line[i - 1]).normalized() + (line[i + 1] - line[i]).normalized();
    }
    d.normalize();
    out.push_back(line[i] + offset * Vec2(-d.y(), d.x()));
  }
  return out;
}

bool PointInPolygon(const std::vector<Vec2>& poly, const Vec2& p) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

}  // namespace mapunc::synth
