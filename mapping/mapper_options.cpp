#include "mapping/mapper_options.hpp"

namespace mapunc::mapping {

double BevOptions::OwnBodyFromRow(const std::string& channel) const {
  for (const OwnBodyRows& b : own_body)
    if (b.channel == channel) return b.from_row;
  return 1.0;
}

namespace {

BevOptions ParseBev(ConfigReader c) {
  BevOptions o;
  o.cell_size_m = c.Double("cell_size_m", 0.05, 1.0);
  o.decode_reduction = c.Int("decode_reduction", 1, 8);
  if (o.decode_reduction != 1 && o.decode_reduction != 2 && o.decode_reduction != 4 &&
      o.decode_reduction != 8)
    throw c.Error("decode_reduction", "must be 1, 2, 4 or 8");
  o.min_depth_m = c.Double("min_depth_m", 0.1, 20.0);
  o.max_gsd_m = c.Double("max_gsd_m", 0.01, 10.0);
  o.exposure_alignment = c.Bool("exposure_alignment");
  o.body_registration = c.Bool("body_registration");
  o.pose_tilt_window_s = c.Double("pose_tilt_window_s", 0.0, 30.0);
  // The tilt counts as known once half the window holds poses (10 Hz): a window
  // shorter than that would never know it.
  if (o.pose_tilt_window_s > 0.0 && o.pose_tilt_window_s < 0.5)
    throw c.Error("pose_tilt_window_s", "must be 0 (off) or at least 0.5 s");
  o.exposure_tolerance = c.Double("exposure_tolerance", 0.0, 1.0);
  o.max_exposure_gain = c.Double("max_exposure_gain", 1.0, 10.0);
  o.object_mask = c.Bool("object_mask");
  o.object_mask_margin_m = c.Double("object_mask_margin_m", 0.0, 5.0);
  o.object_mask_reach_m = c.Double("object_mask_reach_m", 0.0, 200.0);
  for (ConfigReader b : c.ChildList("own_body")) {
    OwnBodyRows rows;
    rows.channel = b.String("channel");
    rows.from_row = b.Double("from_row", 0.5, 1.0);
    o.own_body.push_back(rows);
  }
  return o;
}

DashPatternOptions ParseDashPattern(ConfigReader c) {
  DashPatternOptions o;
  o.min_dash_m = c.Double("min_dash_m", 0.1, 30.0);
  o.max_dash_m = c.Double("max_dash_m", 0.1, 30.0);
  if (o.max_dash_m < o.min_dash_m) throw c.Error("max_dash_m", "must not be below min_dash_m");
  o.min_gap_m = c.Double("min_gap_m", 0.1, 60.0);
  o.max_gap_m = c.Double("max_gap_m", 0.1, 60.0);
  if (o.max_gap_m < o.min_gap_m) throw c.Error("max_gap_m", "must not be below min_gap_m");
  o.regular_m = c.Double("regular_m", 0.0, 10.0);
  o.irregular_m = c.Double("irregular_m", 0.0, 10.0);
  o.short_gap_m = c.Double("short_gap_m", 0.0, 30.0);
  return o;
}

AngleGateOptions ParseAngleGates(ConfigReader c) {
  AngleGateOptions o;
  o.stripes_parallel_deg = c.Double("stripes_parallel_deg", 0.0, 90.0);
  o.dash_join_deg = c.Double("dash_join_deg", 0.0, 90.0);
  o.boundary_turn_deg = c.Double("boundary_turn_deg", 0.0, 180.0);
  o.line_join_deg = c.Double("line_join_deg", 0.0, 90.0);
  o.cut_direction_deg = c.Double("cut_direction_deg", 0.0, 90.0);
  o.along_heading_deg = c.Double("along_heading_deg", 0.0, 90.0);
  return o;
}

ExtractionOptions ParseExtraction(ConfigReader c) {
  ExtractionOptions o;
  o.marking_contrast = c.Double("marking_contrast", 1.0, 255.0);
  o.marking_max_width_m = c.Double("marking_max_width_m", 0.05, 2.0);
  o.marking_side_m = c.Double("marking_side_m", 0.0, 3.0);
  o.two_sided_fraction = c.Double("two_sided_fraction", 0.0, 1.0);
  o.side_quality = c.Bool("side_quality");
  o.paint_joins_paint = c.Bool("paint_joins_paint");
  o.texture_window_m = c.Double("texture_window_m", 0.0, 20.0);
  o.shadow_gain_max = c.Double("shadow_gain_max", 1.0, 10.0);
  o.min_divider_length_m = c.Double("min_divider_length_m", 0.0, 60.0);
  o.dash_join_gap_m = c.Double("dash_join_gap_m", 0.0, 60.0);
  o.piece_evidence_m = c.Double("piece_evidence_m", 0.0, 10.0);
  o.join_lateral_m = c.Double("join_lateral_m", 0.0, 5.0);
  o.extend_to_edge_m = c.Double("extend_to_edge_m", 0.0, 60.0);
  o.crossing_stripe_min_m = c.Double("crossing_stripe_min_m", 0.05, 5.0);
  o.crossing_stripe_max_m = c.Double("crossing_stripe_max_m", 0.05, 5.0);
  if (o.crossing_stripe_max_m < o.crossing_stripe_min_m)
    throw c.Error("crossing_stripe_max_m", "must not be below crossing_stripe_min_m");
  o.crossing_min_stripes = c.Int("crossing_min_stripes", 1, 100);
  o.ladder_crossings = c.Bool("ladder_crossings");
  o.crossing_asphalt_factor = c.Double("crossing_asphalt_factor", 0.0, 20.0);
  o.road_contrast = c.Double("road_contrast", 1.0, 255.0);
  o.min_boundary_length_m = c.Double("min_boundary_length_m", 0.0, 60.0);
  o.boundary_extend_m = c.Double("boundary_extend_m", 0.0, 100.0);
  o.min_quality = c.Double("min_quality", 0.0, 1.0);
  o.radial_reject_m = c.Double("radial_reject_m", 0.0, 10.0);
  o.join_corners = c.Bool("join_corners");
  o.side_road_kerbs = c.Bool("side_road_kerbs");
  o.cut_at_seen_stripes = c.Bool("cut_at_seen_stripes");
  o.centerlines = c.Bool("centerlines");
  o.continue_to_crossing_m = c.Double("continue_to_crossing_m", 0.0, 30.0);
  o.boundary_range_inset_m = c.Double("boundary_range_inset_m", 0.0, 5.0);
  o.crossing_hidden_stripes_m = c.Double("crossing_hidden_stripes_m", 0.0, 30.0);
  o.crossing_max_stripe_pitch_m = c.Double("crossing_max_stripe_pitch_m", 0.2, 10.0);
  o.crossing_cut_margin_m = c.Double("crossing_cut_margin_m", 0.0, 5.0);
  o.boundary_crossing_cut_m = c.Double("boundary_crossing_cut_m", 0.0, 10.0);
  o.crossing_grow_m = c.Double("crossing_grow_m", 0.0, 60.0);
  o.crossing_mouth_join_m = c.Double("crossing_mouth_join_m", 0.0, 30.0);
  o.boundary_join_gap_m = c.Double("boundary_join_gap_m", 0.0, 60.0);
  o.boundary_join_lateral_m = c.Double("boundary_join_lateral_m", 0.0, 10.0);
  o.boundary_min_seen_m = c.Double("boundary_min_seen_m", 0.0, 60.0);
  o.well_seen_boundary_m = c.Double("well_seen_boundary_m", 0.1, 200.0);
  o.min_boundary_final_m = c.Double("min_boundary_final_m", 0.0, 60.0);
  o.kerb_inset_m = c.Double("kerb_inset_m", 0.0, 1.0);
  o.kerb_trim_m = c.Double("kerb_trim_m", 0.0, 10.0);
  o.dash_pattern = ParseDashPattern(c.Child("dash_pattern"));
  o.angle_gates = ParseAngleGates(c.Child("angle_gates"));
  return o;
}

UncertaintyOptions ParseUncertainty(ConfigReader c) {
  UncertaintyOptions o;
  o.pixel_noise_px = c.Double("pixel_noise_px", 0.0, 50.0);
  o.pitch_sigma_rad = c.Double("pitch_sigma_rad", 0.0, 0.5);
  o.yaw_sigma_rad = c.Double("yaw_sigma_rad", 0.0, 0.5);
  o.height_sigma_m = c.Double("height_sigma_m", 0.0, 1.0);
  o.gap_b_per_m = c.Double("gap_b_per_m", 0.0, 10.0);
  o.end_b_m = c.Double("end_b_m", 0.0, 50.0);
  o.extended_end_b_m = c.Double("extended_end_b_m", 0.0, 50.0);
  o.visible_end_b_m = c.Double("visible_end_b_m", 0.0, 50.0);
  o.piece_b_per_m = c.Double("piece_b_per_m", 0.0, 10.0);
  o.anchored_piece_b_per_m = c.Double("anchored_piece_b_per_m", 0.0, 10.0);
  o.piece_free_length_m = c.Double("piece_free_length_m", 0.0, 100.0);
  o.along_floor_b_m = c.Double("along_floor_b_m", 0.0, 10.0);
  o.along_geometry = c.Bool("along_geometry");
  o.scale_pose_prior = c.Bool("scale_pose_prior");
  o.crossing_extent_b_m = c.Double("crossing_extent_b_m", 0.0, 50.0);
  o.crossing_end_b_m = c.Double("crossing_end_b_m", 0.0, 50.0);
  o.crossing_grown_b_per_m = c.Double("crossing_grown_b_per_m", 0.0, 10.0);
  o.crossing_grown_free_m = c.Double("crossing_grown_free_m", 0.0, 30.0);
  o.crossing_open_end_b_m = c.Double("crossing_open_end_b_m", 0.0, 50.0);
  o.snr_reference = c.Double("snr_reference", 0.1, 1000.0);
  o.contrast_reference = c.Double("contrast_reference", 1.0, 255.0);
  o.edge_step_reference = c.Double("edge_step_reference", 1.0, 100.0);
  o.unobserved_b_m = c.Double("unobserved_b_m", 0.0, 100.0);
  o.min_b_m = c.Double("min_b_m", 1e-4, 10.0);
  o.max_b_m = c.Double("max_b_m", 0.01, 100.0);
  if (o.max_b_m < o.min_b_m) throw c.Error("max_b_m", "must not be below min_b_m");
  o.calibration_factor = c.Double("calibration_factor", 0.01, 100.0);
  o.boundary_calibration_factor = c.Double("boundary_calibration_factor", 0.01, 100.0);
  o.along_calibration_factor = c.Double("along_calibration_factor", 0.01, 100.0);
  o.closed_calibration_factor = c.Double("closed_calibration_factor", 0.01, 100.0);
  return o;
}

StreamingOptions ParseStreaming(ConfigReader c) {
  StreamingOptions o;
  o.enabled = c.Bool("enabled");
  o.match_distance_m = c.Double("match_distance_m", 0.0, 20.0);
  o.process_noise_m = c.Double("process_noise_m", 0.0, 10.0);
  o.correlation = c.Double("correlation", 0.0, 1.0);
  o.max_unseen_frames = c.Int("max_unseen_frames", 0, 1000);
  o.confirm_frames = c.Int("confirm_frames", 1, 100);
  o.bev_fusion = c.Bool("bev_fusion");
  o.bev_decay = c.Double("bev_decay", 0.0, 0.99);
  o.bev_seen_weight = c.Double("bev_seen_weight", 0.0, 1.0);
  o.piece_cuts = c.Bool("piece_cuts");
  o.piece_cut_decay = c.Double("piece_cut_decay", 0.0, 0.99);
  o.piece_cut_min_evidence = c.Double("piece_cut_min_evidence", 0.0, 100.0);
  o.piece_cut_match_m = c.Double("piece_cut_match_m", 0.1, 20.0);
  return o;
}

}  // namespace

ScoreOptions ParseScore(ConfigReader c) {
  ScoreOptions o;
  o.seen_gap_m = c.Double("seen_gap_m", 0.0, 60.0);
  o.seen_exponent = c.Double("seen_exponent", 0.0, 10.0);
  o.full_length_m = c.Double("full_length_m", 0.0, 100.0);
  o.edge_step_full = c.Double("edge_step_full", 1.0, 100.0);
  return o;
}

MapperOptions ParseMapperOptions(ConfigReader cfg) {
  MapperOptions o;
  o.backend = cfg.Enum("backend", {"geometric"});
  o.range_x_m = cfg.Double("range_x_m", 1.0, 400.0);
  o.range_y_m = cfg.Double("range_y_m", 1.0, 400.0);
  o.num_vertices = cfg.Int("num_vertices", 2, 100);
  o.bev = ParseBev(cfg.Child("bev"));
  o.extraction = ParseExtraction(cfg.Child("extraction"));
  o.uncertainty = ParseUncertainty(cfg.Child("uncertainty"));
  o.streaming = ParseStreaming(cfg.Child("streaming"));
  o.score = ParseScore(cfg.Child("score"));
  return o;
}

}  // namespace mapunc::mapping
