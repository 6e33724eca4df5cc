// Options of the goal-based predictor, parsed strictly from YAML (the
// `predictor:` section of configs/predictor.yaml). No silent defaults: every
// key must be present. The members carry no values of their own (zero until
// parsed): the YAML is the one source, tests load it
// (tests/support/shipped_config.hpp).
#pragma once

#include "common/config_reader.hpp"
#include "prediction/mode_selection.hpp"

namespace mapunc::prediction {

struct PredictorOptions {
  // Horizon and output.
  int history_steps{};  // 2 s at 10 Hz
  int future_steps{};   // 3 s at 10 Hz
  double step_s{};
  int num_modes{};

  // The paper's ablation switch: false treats every b as zero, nothing else changes.
  bool use_map_uncertainty{};

  // Goal candidates.
  double goal_spacing_m{};        // along lanes
  double lane_search_radius_m{};  // lateral distance for a lane to be a start lane
  double lane_max_heading_diff_rad{};
  double lane_connect_distance_m{};  // end of one lane to the start of the next
  double max_accel_mps2{};
  double max_decel_mps2{};
  double max_lateral_accel_mps2{};
  double max_speed_mps{};
  double yaw_trend_s{};           // the yaw rate extrapolated: 1 s mean + this x its rate of change
  double yaw_rate_persistence{};  // share of that yaw rate kept over the horizon, on average

  // Scoring (log-likelihood terms).
  double accel_scale_mps2{};      // Laplace scale of the required acceleration (above a_obs/2)
  double brake_scale_mps2{};      // ... and of the required deceleration (below it)
  double yaw_rate_scale_rps{};    // Laplace scale of a yaw-rate change (kinematic goals)
  double heading_scale_rad{};     // Laplace scale of the lane/agent heading mismatch
  double driver_lateral_b_m{};    // Laplace scale of a driver's wander about its line, per pose
  double driver_offset_b_m{};     // ... and of the line's own offset from the lane centre
  double lane_match_history_s{};  // a lane is matched against the agent's poses this far back
  double kinematic_prior{};       // prior weight of a kinematic (map-free) goal
  double road_weight{};           // weight of log P(path inside the road)
  double boundary_floor_b_m{};    // scale added to every boundary b (also when b = 0)
  double road_probability_floor{};

  // Lateral fusion of lane path and kinematic extrapolation.
  double kinematic_sigma0_m{};      // kinematic lateral std at t = 0
  double kinematic_sigma_growth{};  // std grows by this * t^2 (m / s^2)
  double lane_end_spread_per_m{};   // past a lane's mapped end its lateral std grows by this

  // Mode selection.
  ModeSelection mode_selection = ModeSelection::kGreedy;
  double nms_radius_m{};
  double probability_temperature{};

  // Output uncertainty: b(t) = b0 + b_growth * t + map term.
  double output_b0_m{};
  double output_b_growth_mps{};

  // Stationary mode (vehicles): P(stay put) = max_probability * exp(-v / speed_scale), v the
  // larger of the current speed and the distance moved over the history per second.
  double stationary_max_probability{};
  double stationary_speed_scale_mps{};

  // Pedestrians.
  double pedestrian_max_speed_mps{};

  // Map age beyond which the map is stale and the kinematic fallback is used.
  double max_map_age_s{};
  // Map elements farther than this from an agent are not looked at.
  double map_radius_m{};
};

/// Reads every key of a `predictor:` mapping; throws ConfigError with the key path.
PredictorOptions ParsePredictorOptions(ConfigReader cfg);

}  // namespace mapunc::prediction
