// Ego state, tracked agents and predicted trajectories as the core sees them.
// Positions are in the global frame of the drive unless a name says otherwise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry.hpp"

namespace mapunc {

enum class AgentClass : int { kVehicle = 0, kPedestrian = 1, kCyclist = 2, kOther = 3 };
constexpr int kNumAgentClasses = 4;
inline const char* const kAgentClassNames[kNumAgentClasses] = {"vehicle", "pedestrian", "cyclist",
                                                               "other"};

struct EgoState {
  int64_t stamp_ns = 0;
  Pose3 pose;                         // ego in the global frame
  double vx_mps = 0.0, vy_mps = 0.0;  // global-frame velocity
  double yaw_rate_rps = 0.0;
  double ax_mps2 = 0.0, ay_mps2 = 0.0;  // global-frame acceleration
};

struct AgentState {
  uint32_t id = 0;  // stable per instance within a drive
  AgentClass cls = AgentClass::kOther;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double yaw_rad = 0.0;
  double vx_mps = 0.0, vy_mps = 0.0;
  double length_m = 0.0, width_m = 0.0, height_m = 0.0;
  double existence_prob = 1.0;
};

struct TrackedObjects {
  int64_t stamp_ns = 0;
  std::vector<AgentState> agents;
};

/// One future step: Laplace location and scale per axis (global frame).
struct TrajectoryStep {
  double x = 0.0, y = 0.0, b_x = 0.0, b_y = 0.0;
};

struct TrajectoryMode {
  double probability = 0.0;
  std::vector<TrajectoryStep> steps;  // steps[k] at t0 + (k + 1) * step_s
};

struct AgentPrediction {
  uint32_t agent_id = 0;
  AgentClass cls = AgentClass::kOther;
  std::vector<TrajectoryMode> modes;  // probabilities sum to 1
};

struct PredictionSet {
  int64_t stamp_ns = 0;         // t0 of every trajectory
  int64_t map_stamp_ns = 0;     // map used (0: none)
  int64_t tracks_stamp_ns = 0;  // tracks used
  double step_s = 0.1;
  std::vector<AgentPrediction> agents;
};

}  // namespace mapunc
