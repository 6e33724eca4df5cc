#include "prediction/predictor_options.hpp"

#include <string>

namespace mapunc::prediction {

PredictorOptions ParsePredictorOptions(ConfigReader cfg) {
  PredictorOptions o;
  o.history_steps = cfg.Int("history_steps", 2, 100);
  o.future_steps = cfg.Int("future_steps", 1, 80);
  o.step_s = cfg.Double("step_s", 0.01, 1.0);
  o.num_modes = cfg.Int("num_modes", 1, 10);
  o.use_map_uncertainty = cfg.Bool("use_map_uncertainty");

  ConfigReader goals = cfg.Child("goals");
  o.goal_spacing_m = goals.Double("spacing_m", 0.1, 10.0);
  o.lane_search_radius_m = goals.Double("lane_search_radius_m", 0.5, 20.0);
  o.lane_max_heading_diff_rad = goals.Double("lane_max_heading_diff_rad", 0.05, 3.2);
  o.lane_connect_distance_m = goals.Double("lane_connect_distance_m", 0.0, 10.0);
  o.map_radius_m = goals.Double("map_radius_m", 10.0, 500.0);

  ConfigReader kin = cfg.Child("kinematics");
  o.max_accel_mps2 = kin.Double("max_accel_mps2", 0.1, 20.0);
  o.max_decel_mps2 = kin.Double("max_decel_mps2", 0.1, 20.0);
  o.max_lateral_accel_mps2 = kin.Double("max_lateral_accel_mps2", 0.1, 20.0);
  o.max_speed_mps = kin.Double("max_speed_mps", 1.0, 100.0);
  o.pedestrian_max_speed_mps = kin.Double("pedestrian_max_speed_mps", 0.1, 15.0);
  o.yaw_trend_s = kin.Double("yaw_trend_s", 0.0, 2.0);
  o.yaw_rate_persistence = kin.Double("yaw_rate_persistence", 0.0, 1.5);

  ConfigReader score = cfg.Child("scoring");
  o.accel_scale_mps2 = score.Double("accel_scale_mps2", 0.01, 20.0);
  o.brake_scale_mps2 = score.Double("brake_scale_mps2", 0.01, 20.0);
  o.yaw_rate_scale_rps = score.Double("yaw_rate_scale_rps", 0.001, 5.0);
  o.heading_scale_rad = score.Double("heading_scale_rad", 0.001, 5.0);
  o.driver_lateral_b_m = score.Double("driver_lateral_b_m", 0.01, 5.0);
  o.driver_offset_b_m = score.Double("driver_offset_b_m", 0.0, 5.0);
  o.lane_match_history_s = score.Double("lane_match_history_s", 0.0, 1.9);
  o.kinematic_prior = score.Double("kinematic_prior", 1e-6, 1.0);
  o.road_weight = score.Double("road_weight", 0.0, 10.0);
  o.boundary_floor_b_m = score.Double("boundary_floor_b_m", 0.01, 5.0);
  o.road_probability_floor = score.Double("road_probability_floor", 1e-9, 0.5);
  o.kinematic_sigma0_m = score.Double("kinematic_sigma0_m", 0.001, 10.0);
  o.kinematic_sigma_growth = score.Double("kinematic_sigma_growth", 0.0, 10.0);
  o.lane_end_spread_per_m = score.Double("lane_end_spread_per_m", 0.0, 10.0);

  ConfigReader stationary = cfg.Child("stationary");
  o.stationary_max_probability = stationary.Double("max_probability", 0.0, 0.99);
  o.stationary_speed_scale_mps = stationary.Double("speed_scale_mps", 0.01, 10.0);

  ConfigReader modes = cfg.Child("modes");
  const std::string selection = modes.Enum(
      "selection",
      {ModeSelectionName(ModeSelection::kGreedy), ModeSelectionName(ModeSelection::kCoverage)});
  o.mode_selection = selection == ModeSelectionName(ModeSelection::kCoverage)
                         ? ModeSelection::kCoverage
                         : ModeSelection::kGreedy;
  o.nms_radius_m = modes.Double("nms_radius_m", 0.0, 20.0);
  o.probability_temperature = modes.Double("probability_temperature", 0.01, 100.0);

  ConfigReader out = cfg.Child("output_scale");
  o.output_b0_m = out.Double("b0_m", 0.0, 10.0);
  o.output_b_growth_mps = out.Double("growth_mps", 0.0, 10.0);

  o.max_map_age_s = cfg.Double("max_map_age_s", 0.0, 60.0);
  return o;
}

}  // namespace mapunc::prediction
