// Options of the goal-based predictor, parsed strictly from YAML (the
// `predictor:` section of configs/predictor.yaml). No silent defaults: every
// key must be present; the defaults below only serve tests and benchmarks.
#pragma once

#include "common/config_reader.hpp"

namespace mapunc::prediction {

struct PredictorOptions {
  // Horizon and output.
  int history_steps = 20;  // 2 s at 10 Hz
  int future_steps = 30;   // 3 s at 10 Hz
  double step_s = 0.1;
  int num_modes = 6;

  // The paper's ablation switch: false treats every b as zero, nothing else changes.
  bool use_map_uncertainty = true;

  // Goal candidates.
  double goal_spacing_m = 1.0;        // along lanes
  double lane_search_radius_m = 4.0;  // lateral distance for a lane to be a start lane
  double lane_max_heading_diff_rad = 0.9;
  double lane_connect_distance_m = 2.5;  // end of one lane to the start of the next
  double max_accel_mps2 = 3.0;
  double max_decel_mps2 = 6.0;
  double max_lateral_accel_mps2 = 4.0;
  double max_speed_mps = 25.0;

  // Scoring (log-likelihood terms).
  double accel_scale_mps2 = 1.0;     // Laplace scale of the required acceleration (above a_obs/2)
  double brake_scale_mps2 = 2.5;     // ... and of the required deceleration (below it)
  double yaw_rate_scale_rps = 0.1;   // Laplace scale of a yaw-rate change (kinematic goals)
  double heading_scale_rad = 0.3;    // Laplace scale of the lane/agent heading mismatch
  double driver_lateral_b_m = 0.3;   // Laplace scale of a driver's offset from the lane centre
  double kinematic_prior = 0.3;      // prior weight of a kinematic (map-free) goal
  double road_weight = 0.25;         // weight of log P(path inside the road)
  double boundary_floor_b_m = 0.15;  // scale added to every boundary b (also when b = 0)
  double road_probability_floor = 1e-3;

  // Lateral fusion of lane path and kinematic extrapolation.
  double kinematic_sigma0_m = 0.1;       // kinematic lateral std at t = 0
  double kinematic_sigma_growth = 0.35;  // std grows by this * t^2 (m / s^2)

  // Mode selection.
  double nms_radius_m = 2.0;
  double probability_temperature = 1.0;

  // Output uncertainty: b(t) = b0 + b_growth * t + map term.
  double output_b0_m = 0.1;
  double output_b_growth_mps = 0.3;

  // Pedestrians.
  double pedestrian_max_speed_mps = 3.0;

  // Map age beyond which the map is stale and the kinematic fallback is used.
  double max_map_age_s = 1.0;
  // Map elements farther than this from an agent are not looked at.
  double map_radius_m = 80.0;
};

/// Reads every key of a `predictor:` mapping; throws ConfigError with the key path.
PredictorOptions ParsePredictorOptions(ConfigReader cfg);

}  // namespace mapunc::prediction
