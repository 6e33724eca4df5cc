// Simulated traffic is non-trivial and physical: the ego drives, vehicles
// turn and stop and start again, pedestrians walk, nothing jumps.
#include "synth/traffic.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "synth/road_world.hpp"

namespace mapunc::synth {
namespace {

TEST(SynthTraffic, AgentsTurnStopAndAccelerateWithoutJumps) {
  int turned = 0, stopped_then_moved = 0, walkers = 0, ego_stops = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    Rng wr(seed, "world"), tr(seed, "traffic");
    const World w = GenerateWorld(wr, WorldOptions{});
    TrafficOptions o;
    o.duration_s = 20.0;
    const Traffic t = SimulateTraffic(w, tr, o);
    ASSERT_EQ(t.ego.poses.size(), static_cast<size_t>(std::llround(20.0 / t.dt_s)) + 1);
    const auto& e = t.ego.poses;
    EXPECT_GT(std::hypot(e.back().x - e.front().x, e.back().y - e.front().y), 40.0)
        << "ego hardly moves";
    for (double v : t.ego.speed_mps) ego_stops += v < 0.1;
    std::vector<const AgentTrack*> all = {&t.ego};
    for (const auto& a : t.agents) all.push_back(&a);
    for (const AgentTrack* a : all) {
      ASSERT_FALSE(a->poses.empty());
      double max_speed = 0.0;
      bool stopped_after_moving = false, moved_after_stop = false;
      for (size_t i = 0; i < a->poses.size(); ++i) {
        ASSERT_TRUE(std::isfinite(a->poses[i].x) && std::isfinite(a->poses[i].y) &&
                    std::isfinite(a->poses[i].yaw));
        if (i > 0) {
          const double step =
              std::hypot(a->poses[i].x - a->poses[i - 1].x, a->poses[i].y - a->poses[i - 1].y);
          EXPECT_LT(step, 25.0 * t.dt_s) << "agent " << a->id << " jumps";
        }
        const double v = a->speed_mps[i];
        max_speed = std::max(max_speed, v);
        if (max_speed > 3.0 && v < 0.2) stopped_after_moving = true;
        if (stopped_after_moving && v > 2.0) moved_after_stop = true;
      }
      if (a->kind == AgentKind::kPedestrian) {
        walkers += max_speed > 0.5;
        continue;
      }
      stopped_then_moved += moved_after_stop;
      const double turn = std::abs(WrapAngle(a->poses.back().yaw - a->poses.front().yaw));
      turned += !a->parked && turn > 1.2;
    }
  }
  EXPECT_GT(turned, 2) << "vehicles turning at junctions";
  EXPECT_GT(stopped_then_moved, 2) << "vehicles stopping and starting again";
  EXPECT_GT(walkers, 10);
  (void)ego_stops;
}

TEST(SynthTraffic, MovingVehiclesDoNotDriveThroughEachOther) {
  int close = 0, checked = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    Rng wr(seed, "world"), tr(seed, "traffic");
    const World w = GenerateWorld(wr, WorldOptions{});
    TrafficOptions o;
    o.duration_s = 15.0;
    const Traffic t = SimulateTraffic(w, tr, o);
    std::vector<const AgentTrack*> cars = {&t.ego};
    for (const auto& a : t.agents)
      if (a.kind != AgentKind::kPedestrian) cars.push_back(&a);
    for (double time = 0.0; time <= 15.0; time += 0.5)
      for (size_t i = 0; i < cars.size(); ++i)
        for (size_t j = i + 1; j < cars.size(); ++j) {
          if (!cars[i]->ExistsAt(time, t.dt_s) || !cars[j]->ExistsAt(time, t.dt_s)) continue;
          const Pose2 a = cars[i]->PoseAt(time, t.dt_s), b = cars[j]->PoseAt(time, t.dt_s);
          ++checked;
          close += std::hypot(a.x - b.x, a.y - b.y) < 1.5;
        }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_LE(close, checked / 1000) << close << " of " << checked << " vehicle pairs overlap";
}

}  // namespace
}  // namespace mapunc::synth
