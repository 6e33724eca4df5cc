// The ego vehicle as one more agent to predict: one definition for the
// service, the offline experiment and the run's ablation.
#pragma once

#include "common/agent_types.hpp"
#include "common/geometry.hpp"

namespace mapunc::prediction {

// The reserved track id of the ego's own prediction (the IDL contract's 0xFFFFFFFF).
constexpr uint32_t kEgoTrackId = 0xFFFFFFFFu;
// Footprint given to the ego (a mid-size car); the ego state carries none.
constexpr double kEgoLengthM = 4.5;
constexpr double kEgoWidthM = 1.9;

/// The ego state moved `dt_s` ahead by its velocity and yaw rate, as a vehicle agent.
inline AgentState EgoAsAgent(const EgoState& e, double dt_s = 0.0) {
  AgentState a;
  a.id = kEgoTrackId;
  a.cls = AgentClass::kVehicle;
  a.x_m = e.pose.translation.x() + e.vx_mps * dt_s;
  a.y_m = e.pose.translation.y() + e.vy_mps * dt_s;
  a.z_m = e.pose.translation.z();
  a.yaw_rad = WrapAngle(YawOf(e.pose.rotation) + e.yaw_rate_rps * dt_s);
  a.vx_mps = e.vx_mps;
  a.vy_mps = e.vy_mps;
  a.length_m = kEgoLengthM;
  a.width_m = kEgoWidthM;
  return a;
}

}  // namespace mapunc::prediction
