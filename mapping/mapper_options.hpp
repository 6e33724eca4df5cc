// Options of the mappers, parsed strictly from the `mapper:` section of
// configs/mapper.yaml (every key required; see docs/mapper.md for meanings).
// The members carry no values of their own (zero until parsed): the YAML is
// the one source of every shipped value, and tests that mean "the shipped
// mapper" load it (tests/support/shipped_config.hpp).
#pragma once

#include <string>
#include <vector>

#include "common/config_reader.hpp"

namespace mapunc::mapping {

// Image rows where a camera sees the vehicle it is mounted on (a boot lid, a
// bonnet): the BEV would take that paintwork for bright ground just beside the
// ego, and a lateral line along it.
struct OwnBodyRows {
  std::string channel;  // camera channel, e.g. CAM_BACK
  double from_row{};    // fraction of the image height from which rows show the vehicle
};

struct BevOptions {
  double cell_size_m{};    // BEV grid resolution
  int decode_reduction{};  // JPEGs decoded at 1/N (1, 2, 4 or 8) with IMREAD_REDUCED_*
  double min_depth_m{};    // ground points closer to a camera than this are not used
  double max_gsd_m{};      // cells a camera sees coarser than this are left to others
  // Per-camera exposure alignment from the cameras' overlaps (exposure_gains.hpp):
  // gains within exposure_tolerance of 1 are not applied; each at most max_exposure_gain.
  bool exposure_alignment{};
  double exposure_tolerance{};
  double max_exposure_gain{};
  bool body_registration{};  // the body's pitch and roll per frame from the ground
                             // (body_registration.hpp)
  // The body's pitch and roll per frame from the ego pose, less their mean over
  // this many seconds before it (body_tilt.hpp); 0: the rig is taken at rest.
  double pose_tilt_window_s{};
  // Tracked objects' boxes (CameraSet::tracked_objects) masked in the images
  // (object_mask.hpp): grown by object_mask_margin_m, within object_mask_reach_m.
  bool object_mask{};
  double object_mask_margin_m{};
  double object_mask_reach_m{};
  std::vector<OwnBodyRows> own_body;  // cameras that see the vehicle itself; others see none
  /// The first row (fraction of the height) of camera `channel` that shows the vehicle; 1 if none.
  double OwnBodyFromRow(const std::string& channel) const;
};

// What makes a chain of dashes a regular dash pattern, and which of its
// dashes and gaps are irregular (a road-piece end; dash_splits.hpp).
struct DashPatternOptions {
  double min_dash_m{};  // median dash length range of a dash pattern
  double max_dash_m{};
  double min_gap_m{};  // median gap range of a dash pattern
  double max_gap_m{};
  double regular_m{};    // a dash within this of the median is regular (two needed)
  double irregular_m{};  // a dash this much longer or shorter than the median is irregular
  double short_gap_m{};  // a gap this much shorter than the median is irregular
};

// Angle gates of the detectors, degrees.
struct AngleGateOptions {
  double stripes_parallel_deg{};  // stripes of one zebra at most this far from parallel
  double dash_join_deg{};         // dashes joined into one divider at most this far apart
  double boundary_turn_deg{};     // a road outline turning more than this (over ~1 m) is cut
  double line_join_deg{};         // boundary pieces joined across a gap within this
  double cut_direction_deg{};     // a road-piece cut cuts lines within this of its direction
  double along_heading_deg{};     // a divider within this of the heading may pass the rig
};

struct ExtractionOptions {
  double marking_contrast{};     // min brightness over local asphalt (0-255) of a marking
  double marking_max_width_m{};  // wider bright structures are not painted lines
  // A painted line is brighter than the asphalt on BOTH sides: sampled this
  // far beyond its edges, the darker side must lie at least
  // two_sided_fraction x the marking threshold below it (a shadow's or a
  // smear's edge is bright on one side only).
  double marking_side_m{};
  double two_sided_fraction{};
  // A divider's quality x min(1, side contrast / top-hat contrast): paint as
  // bright above the asphalt on both sides as its top-hat says is full evidence.
  bool side_quality{};
  // Divider chains join paint (brighter than the ground on both sides) only to paint, and
  // the other pieces (kerb stones, the edges of shadows and smears) only to each other.
  bool paint_joins_paint{};
  // Dividers' SNR against the ground's own texture within this window (m; 0: the BEV-wide
  // noise only): gravel, grass, cobbles and smeared facades are full of bright specks.
  double texture_window_m{};
  // Lane lines' top-hat x (the ego's asphalt / the local background), clamped to
  // [1, shadow_gain_max] (1: off): paint in a shadow keeps its contrast
  // (mapping/illumination_gain.hpp).
  double shadow_gain_max{};
  double min_divider_length_m{};  // shorter line evidence is dropped
  double dash_join_gap_m{};       // dashes closer than this along a line join one divider
  // A divider's evidence: its paint's length plus this much per further piece that follows
  // the one before at the chain's pitch (m; 0: the paint only). Pieces in line at one pitch
  // by chance are rare, so a row of short dashes is a line though its paint adds up to little.
  double piece_evidence_m{};
  double join_lateral_m{};         // max lateral offset of joined dash pieces
  double extend_to_edge_m{};       // lines ending this close to the range edge are extended
  double crossing_stripe_min_m{};  // stripe width range of a zebra crossing
  double crossing_stripe_max_m{};
  int crossing_min_stripes{};  // fewer stripes: not a crossing
  bool ladder_crossings{};     // also crossings painted as ladders: rails and rungs
                               // (ladder_crossings.hpp)
  // A zebra is painted on the road: the ground between its stripes (the
  // opening's background over its polygon) must lie within this many road
  // thresholds of the asphalt (window bands of a smeared facade do not). 0: off.
  double crossing_asphalt_factor{};
  double road_contrast{};  // min brightness step asphalt -> kerb/sidewalk/grass
  double min_boundary_length_m{};
  double boundary_extend_m{};  // boundaries ending this close to the range edge are continued to it
  double min_quality{};        // elements with weaker evidence are not reported
  // Lines whose straight fit passes this close to the camera rig are smear
  // edges (radial_lines.hpp): boundaries always, dividers when at an angle to
  // the heading. 0 keeps them.
  double radial_reject_m{};
  bool join_corners{};     // join boundary legs meeting at a junction corner
  bool side_road_kerbs{};  // continue a kerb stopping at a side road's zebra into it
  // Dividers are cut by a crossing's stripes as found, not by the crossing grown to the kerbs
  // (where the stripes are only supposed, paint seen says they are not there).
  bool cut_at_seen_stripes{};
  bool centerlines{};  // derive centerlines between neighbouring lines
  // A divider stopping at most this far before a zebra it runs across is
  // continued to it (lane lines end at the crossing; crossing_cuts.hpp). 0: off.
  double continue_to_crossing_m{};
  // Boundaries ending at the range edge are moved this far inside it, where
  // the ground truth's end (MapTR convention: 0.2 m). 0: off.
  double boundary_range_inset_m{};
  // Data-tuned numbers of the detectors (docs/mapper.md, "Extraction
  // constants", says where each was fitted).
  double crossing_hidden_stripes_m{};  // at most this much of a zebra hidden between found stripes
  double
      crossing_max_stripe_pitch_m{};  // a zebra's stripes have a neighbour at most this far beside
  double crossing_cut_margin_m{};     // dividers through a crossing end this far outside it
  double boundary_crossing_cut_m{};   // boundaries along a crossing's long axis within this: cut
  double crossing_grow_m{};          // crossings grow to a kerb at most this far beyond the stripes
  double crossing_mouth_join_m{};    // corners joined again across a side road's crossing
  double boundary_join_gap_m{};      // boundary pieces facing each other across at most this join
  double boundary_join_lateral_m{};  // ... offset sideways at most this (+10 % of the gap)
  double boundary_min_seen_m{};      // boundaries seen this long are continued to the range edge
  double well_seen_boundary_m{};     // a continued boundary's quality x min(1, seen / this)
  double min_boundary_final_m{};     // boundaries shorter than this after continuing: dropped
  double kerb_inset_m{};             // a kerb line is moved this far towards the road
  double kerb_trim_m{};              // road outline within this of a kerb line is dropped
  DashPatternOptions dash_pattern;
  AngleGateOptions angle_gates;
};

struct UncertaintyOptions {
  double pixel_noise_px{};   // localisation noise of an edge/ridge in full-res pixels
  double pitch_sigma_rad{};  // camera pose (extrinsic + ego pitch) uncertainty
  double yaw_sigma_rad{};
  double height_sigma_m{};
  double gap_b_per_m{};             // b added per metre of distance to the nearest evidence
  double end_b_m{};                 // along-line b of an end where the evidence stops
  double extended_end_b_m{};        // along-line b of an end continued to the range edge
  double visible_end_b_m{};         // along-line b where a solid line's paint visibly stops
  double piece_b_per_m{};           // dividers with a free end: along-line b per metre of length
                                    // (unseen piece ends)
  double anchored_piece_b_per_m{};  // ... with both ends anchored, per metre beyond
  double piece_free_length_m{};     // this length (shorter lines rarely hold one)
  double along_floor_b_m{};         // least along-line b of an open line's vertex
  bool along_geometry{};            // the seeing camera's localisation also along open lines
  bool scale_pose_prior{};          // the rig's pose prior scaled with the measured part
  double crossing_extent_b_m{};     // crossings: b along their long axis (where they end)
  double crossing_grown_b_per_m{};  // ... plus this per metre grown to the kerbs beyond
  double crossing_grown_free_m{};   // this much (the usual stripes-to-kerb gap)
  double crossing_open_end_b_m{};   // ... and this per long-axis end with no kerb in reach
  double crossing_end_b_m{};        // along-line b of a divider's end at a zebra's edge
  double snr_reference{};           // evidence SNR at which pixel noise is pixel_noise_px
  double contrast_reference{};      // evidence contrast (grey levels) likewise
  double edge_step_reference{};     // road-region outlines: brightness step / region threshold
  double unobserved_b_m{};          // b of a vertex in cells no camera saw
  double min_b_m{};
  double max_b_m{};
  // Scale factors on b, fitted on drives other than the scored ones
  // (docs/mapper.md): across dividers (and centerlines), across boundaries,
  // along open lines, and for closed polygons.
  double calibration_factor{};
  double boundary_calibration_factor{};
  double along_calibration_factor{};
  double closed_calibration_factor{};
};

struct StreamingOptions {
  bool enabled{};
  double match_distance_m{};  // Chamfer distance to fuse with a remembered element
  double process_noise_m{};   // b added (in quadrature) per frame of memory (ego motion)
  double correlation{};       // error correlation between frames (0: independent)
  int max_unseen_frames{};    // a remembered element unseen this long is dropped
  // The score of an element seen k frames in a row is scaled by
  // min(1, (k + 0.5) / (confirm_frames + 0.5)): the ground stays, while the
  // edges of smears turn with the camera and are seen once (1: no scaling).
  int confirm_frames{};
  // Road-piece cuts remembered over frames (road_cut_memory.hpp): a cut is
  // made while its evidence (x decay per frame, +1 per frame that finds it)
  // is at least min_evidence; findings within match_m along the road are one.
  // The BEV remembered over frames (bev_memory.hpp): the remembered views'
  // weight is multiplied by bev_decay per 0.1 s, and by bev_seen_weight where
  // a camera sees the cell now.
  bool bev_fusion{};
  double bev_decay{};
  double bev_seen_weight{};
  bool piece_cuts{};
  double piece_cut_decay{};
  double piece_cut_min_evidence{};
  double piece_cut_match_m{};
};

// How the score follows the evidence (evidence_score.hpp).
struct ScoreOptions {
  double seen_gap_m{};     // an interpolated point farther than this from evidence is unseen
  double seen_exponent{};  // score = quality x seen fraction ^ this (0: quality alone)
  double full_length_m{};  // ... x min(1, length / this) for open elements (0: off)
  // ... x clamp((edge step - 1) / (this - 1), 0, 1) for road-region outlines:
  // an edge whose brightness step is only the region's threshold is no
  // evidence of a road edge, one this many times it is full (1: off).
  double edge_step_full{};
};

struct MapperOptions {
  std::string backend{};
  double range_x_m{};  // longitudinal extent, centred on the ego
  double range_y_m{};  // lateral extent
  int num_vertices{};
  BevOptions bev;
  ExtractionOptions extraction;
  UncertaintyOptions uncertainty;
  StreamingOptions streaming;
  ScoreOptions score;
};

/// Parses the `mapper:` mapping; throws ConfigError naming file and key path
/// for a missing, unknown or out-of-range key.
MapperOptions ParseMapperOptions(ConfigReader cfg);

}  // namespace mapunc::mapping
