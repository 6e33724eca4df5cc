// The current motion of an agent estimated from its history: speed along its
// heading, yaw rate and longitudinal acceleration, clamped to what the class
// can do so a noisy track never produces an absurd extrapolation; and what the
// map hypotheses are checked against: its recent poses and how far it moved.
#pragma once

#include <array>

#include "common/geometry.hpp"
#include "prediction/agent_history.hpp"
#include "prediction/predictor_options.hpp"

namespace mapunc::prediction {

struct MotionState {
  Pose2 pose;                 // global
  double speed_mps = 0.0;     // >= 0, along the heading
  double yaw_rate_rps = 0.0;  // the last second's mean, carried forward by its trend
  double accel_mps2 = 0.0;
  // The poses now, lane_match_history_s / 2 and lane_match_history_s ago (as far as the
  // history reaches), newest first: whether the agent has been following a lane.
  std::array<Pose2, 3> recent{};
  int num_recent = 0;
  // Distance moved over the whole history per second: with the speed, how likely the
  // agent is to stay where it is (noise-robust for parked cars with jittery boxes).
  double history_speed_mps = 0.0;
};

MotionState EstimateMotion(const AgentTrack& track, const PredictorOptions& options);

/// The yaw rate the kinematic extrapolation keeps over the horizon, on average: a share
/// (yaw_rate_persistence) of the current one, as turns end.
inline double HorizonYawRate(const MotionState& m, const PredictorOptions& o) {
  return o.yaw_rate_persistence * m.yaw_rate_rps;
}

}  // namespace mapunc::prediction
