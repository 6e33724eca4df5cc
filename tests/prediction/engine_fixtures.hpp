// Synthetic inputs of the predictor engine (and its service): a straight two-lane road as a
// mapper would publish it (ego frame of the map's ego pose), tracks of two
// vehicles on it and the ego's state, all at tick k of a 10 Hz clock.
#pragma once

#include <cmath>
#include <string>

#include "common/agent_types.hpp"
#include "common/map_types.hpp"

namespace mapunc::prediction::testing {

constexpr int64_t kT0 = 1'700'000'000'000'000'000LL;
constexpr int64_t kStep = 100'000'000LL;
constexpr double kRoadYaw = 0.4;  // the road's heading in the global frame
constexpr double kSpeed = 8.0;

inline Eigen::Vector2d OnRoad(double s, double lateral) {
  return {100.0 + s * std::cos(kRoadYaw) - lateral * std::sin(kRoadYaw),
          -50.0 + s * std::sin(kRoadYaw) + lateral * std::cos(kRoadYaw)};
}

inline MapElement Line(uint32_t id, MapClass cls, double lateral, double b, const Pose2& ego) {
  MapElement e;
  e.id = id;
  e.class_probs.fill(0.0);
  e.class_probs[static_cast<int>(cls)] = 1.0;
  e.score = 0.9;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d g = OnRoad(-30.0 + 90.0 * i / 19.0, lateral);
    const Eigen::Vector2d p = ego.FromParent(g);
    e.vertices.push_back({p.x(), p.y(), b, 2.0 * b});
  }
  return e;
}

inline EgoState Ego(int k) {
  EgoState e;
  e.stamp_ns = kT0 + k * kStep;
  const Eigen::Vector2d p = OnRoad(kSpeed * 0.1 * k, -1.75);
  e.pose.translation = {p.x(), p.y(), 0.0};
  e.pose.rotation = QuatFromYaw(kRoadYaw);
  e.vx_mps = kSpeed * std::cos(kRoadYaw);
  e.vy_mps = kSpeed * std::sin(kRoadYaw);
  return e;
}

/// The map a mapper would publish at tick k: in the ego frame at that tick.
inline VectorMap Map(int k) {
  VectorMap m;
  m.stamp_ns = kT0 + k * kStep;
  m.ego_pose = Ego(k).pose.Planar();
  m.producer = "test";
  m.elements = {Line(1, MapClass::kBoundary, 1.75, 0.2, m.ego_pose),
                Line(2, MapClass::kBoundary, -5.25, 0.2, m.ego_pose),
                Line(3, MapClass::kDivider, -1.75, 0.1, m.ego_pose)};
  return m;
}

inline TrackedObjects Tracks(int k) {
  TrackedObjects t;
  t.stamp_ns = kT0 + k * kStep;
  for (uint32_t id : {5u, 9u}) {
    AgentState a;
    a.id = id;
    a.cls = AgentClass::kVehicle;
    const Eigen::Vector2d p = OnRoad(10.0 * id + kSpeed * 0.1 * k, id == 5 ? 0.0 : -3.5);
    a.x_m = p.x();
    a.y_m = p.y();
    a.yaw_rad = kRoadYaw;
    a.vx_mps = kSpeed * std::cos(kRoadYaw);
    a.vy_mps = kSpeed * std::sin(kRoadYaw);
    a.length_m = 4.5;
    a.width_m = 1.9;
    a.height_m = 1.6;
    t.agents.push_back(a);
  }
  return t;
}

}  // namespace mapunc::prediction::testing
