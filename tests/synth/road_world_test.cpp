// The generated road network is consistent: lane arcline paths (integrated as
// the devkit does) follow the lane centrelines, lanes connect end to start,
// and every world has junctions, crossings, dividers and sidewalks.
#include "synth/road_world.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mapunc::synth {
namespace {

/// Pose after `l` metres of one arcline segment with curvature k (devkit's
/// Lie-algebra step), applied to `p`.
Pose2 Advance(const Pose2& p, double k, double l) {
  double dx, dy;
  if (std::abs(k) < 1e-12) {
    dx = l, dy = 0.0;
  } else {
    dx = std::sin(k * l) / k, dy = (1.0 - std::cos(k * l)) / k;
  }
  return {p.x + std::cos(p.yaw) * dx - std::sin(p.yaw) * dy,
          p.y + std::sin(p.yaw) * dx + std::cos(p.yaw) * dy, WrapAngle(p.yaw + k * l)};
}

double DistToPolyline(const std::vector<Vec2>& line, const Vec2& p) {
  double best = 1e18;
  for (size_t i = 1; i < line.size(); ++i) {
    const Vec2 a = line[i - 1], d = line[i] - a;
    const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (a + t * d - p).norm());
  }
  return best;
}

TEST(SynthWorld, ArclinePathsFollowLaneCentrelinesAndLanesConnect) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed, "world");
    const World w = GenerateWorld(rng, WorldOptions{});
    ASSERT_FALSE(w.lanes.empty());
    for (const Lane& l : w.lanes) {
      ASSERT_FALSE(l.arcs.empty()) << l.name;
      Pose2 p = l.arcs.front().start;
      EXPECT_LT((Vec2(p.x, p.y) - l.center.front()).norm(), 0.02) << l.name;
      for (const ArcPiece& a : l.arcs) {
        EXPECT_LT(std::hypot(a.start.x - p.x, a.start.y - p.y), 0.05)
            << l.name << ": pieces not chained";
        const double k = a.kind == 'S' ? 0.0 : (a.kind == 'L' ? 1.0 : -1.0) / a.radius_m;
        for (double s = 0.0; s <= a.length_m; s += 1.0)
          EXPECT_LT(
              DistToPolyline(l.center, Vec2(Advance(a.start, k, s).x, Advance(a.start, k, s).y)),
              0.05)
              << l.name << " at " << s;
        p = Advance(a.start, k, a.length_m);
        EXPECT_LT(std::hypot(a.end.x - p.x, a.end.y - p.y), 0.05)
            << l.name << ": end_pose off the path";
        EXPECT_LT(std::abs(WrapAngle(a.end.yaw - p.yaw)), 0.01) << l.name;
      }
      EXPECT_LT((Vec2(p.x, p.y) - l.center.back()).norm(), 0.05) << l.name;
      for (int o : l.outgoing) {
        EXPECT_LT((w.lanes[o].center.front() - l.center.back()).norm(), 0.05)
            << l.name << " -> " << w.lanes[o].name;
        EXPECT_NE(
            std::find(w.lanes[o].incoming.begin(), w.lanes[o].incoming.end(), &l - &w.lanes[0]),
            w.lanes[o].incoming.end());
      }
    }
    EXPECT_FALSE(w.junctions.empty());
    EXPECT_FALSE(w.crossings.empty());
    EXPECT_FALSE(w.dividers.empty());
    EXPECT_GE(w.main_reference.size(), 2u);
    int connectors = 0;
    for (const Lane& l : w.lanes) connectors += l.connector;
    EXPECT_GT(connectors, 0);
  }
}

}  // namespace
}  // namespace mapunc::synth
