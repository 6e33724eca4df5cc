// The current motion of an agent estimated from its history: speed along its
// heading, yaw rate and longitudinal acceleration, clamped to what the class
// can do so a noisy track never produces an absurd extrapolation.
#pragma once

#include "common/geometry.hpp"
#include "prediction/agent_history.hpp"
#include "prediction/predictor_options.hpp"

namespace mapunc::prediction {

struct MotionState {
  Pose2 pose;              // global
  double speed_mps = 0.0;  // >= 0, along the heading
  double yaw_rate_rps = 0.0;
  double accel_mps2 = 0.0;
};

MotionState EstimateMotion(const AgentTrack& track, const PredictorOptions& options);

}  // namespace mapunc::prediction
