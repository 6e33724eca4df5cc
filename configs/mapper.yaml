# mapunc-mapper: six cameras in, probabilistic vectorized map out (docs/mapper.md).
# Every key is required; a missing, unknown or out-of-range key stops the service.
mapper:
  backend: geometric
  range_x_m: 60.0          # longitudinal extent, centred on the ego
  range_y_m: 30.0          # lateral extent
  num_vertices: 20         # V, evenly spaced along each element
  bev:
    cell_size_m: 0.15      # BEV grid resolution (400 x 200 cells)
    decode_reduction: 2    # JPEGs decoded at 1/2 scale (IMREAD_REDUCED_GRAYSCALE_2)
    min_depth_m: 1.0
    max_gsd_m: 0.6         # cells a camera sees coarser than this are not taken from it
    exposure_alignment: false # cameras brought to one exposure from their overlaps: off, its
                              # estimate helps the dev drives and hurts the scored ones (docs/mapper.md)
    exposure_tolerance: 0.05  # gains all within 5 % of 1: nothing to correct
    max_exposure_gain: 2.0
    body_registration: false  # the body's pitch and roll per frame, found against the BEV memory
                              # and undone before sampling (docs/mapper.md, "Body motion")
    pose_tilt_window_s: 2.0   # the body's pitch and roll from the ego pose, less their mean over
                              # this many seconds before it, undone likewise; 0: off
    object_mask: true         # tracked boxes (tracks topic / the drive's annotations) masked in
                              # the images: parked cars and buses make no lines (docs/mapper.md)
    object_mask_margin_m: 0.3 # each box grown by this on every side (pose, size, motion)
    object_mask_reach_m: 45.0 # boxes farther than this from the ego cannot reach the range
    own_body:                 # where a camera sees its own vehicle (docs/mapper.md): not ground
      - channel: CAM_BACK     # nuScenes: the boot lid fills the bottom of the rear camera
        from_row: 0.9         #   (from 0.91-0.97 of the height; both nuScenes cities, same car)
  extraction:
    marking_contrast: 28.0
    marking_max_width_m: 0.6    # a double centre line (0.3 m) blurs to ~0.5 m
    marking_side_m: 0.3         # asphalt sampled this far beyond a line's edges, both sides
    two_sided_fraction: 0.5     # ... its darker side >= this x the marking threshold below the line
    side_quality: true          # divider quality x min(1, side contrast / top-hat contrast)
    paint_joins_paint: true     # a chain of line pieces joins paint to paint, kerb stones and edges to each other
    texture_window_m: 3.0       # divider SNR against the ground's texture this wide around it (docs/mapper.md)
    shadow_gain_max: 2.0        # lane lines in shadow measured under the ego's light, gain <= this (1: off)
    min_divider_length_m: 3.0
    dash_join_gap_m: 18.0
    piece_evidence_m: 2.0       # a divider's evidence: its paint + this per further piece at the line's pitch (0: paint only)
    join_lateral_m: 0.5
    extend_to_edge_m: 15.0
    crossing_stripe_min_m: 0.35
    crossing_stripe_max_m: 1.2
    crossing_min_stripes: 3
    ladder_crossings: true   # also crossings painted as ladders (rails across the road, rungs between)
    crossing_asphalt_factor: 0.0 # 0: off (2.0 cost crossing AP on the day drive; docs/mapper.md)
    road_contrast: 25.0
    min_boundary_length_m: 4.0
    boundary_extend_m: 60.0  # continue boundaries to the range edge (docs/mapper.md)
    min_quality: 0.3         # elements with weaker evidence (0..1) are not reported
    radial_reject_m: 1.5     # straight lines pointing at the camera rig are smear edges (0: keep)
    join_corners: true       # boundary legs meeting at a junction corner become one line
    side_road_kerbs: true    # a kerb stopping at a side road's zebra turns into the side road
    cut_at_seen_stripes: true # dividers are cut by a zebra's stripes as found, not as grown to the kerbs
    centerlines: false
    # Exact ends (off: measured in docs/mapper.md, "Exact ends"): a divider
    # stopping this close before a zebra is continued to it, and boundaries at
    # the range edge end 0.2 m inside it as the ground truth's do. 0: off.
    continue_to_crossing_m: 0.0
    boundary_range_inset_m: 0.0
    # Data-tuned numbers of the detectors; where each was fitted: docs/mapper.md,
    # "Extraction constants".
    crossing_hidden_stripes_m: 8.0   # a car or pedestrian hides at most this much of a zebra
    crossing_max_stripe_pitch_m: 2.0 # stripes ~1 m apart, one may be lost; lanes >= 3 m
    crossing_cut_margin_m: 0.3       # dividers through a crossing end this far outside it
    boundary_crossing_cut_m: 1.0     # boundaries along a crossing's long axis within this: cut
    crossing_grow_m: 15.0            # crossings grow to a kerb at most this far beyond the stripes
    crossing_mouth_join_m: 5.0       # corners joined again across a side road's crossing
    boundary_join_gap_m: 15.0        # boundary pieces facing each other across at most this join
    boundary_join_lateral_m: 1.2     # ... offset sideways at most this (+10 % of the gap)
    boundary_min_seen_m: 8.0         # boundaries seen this long are continued to the range edge
    well_seen_boundary_m: 30.0       # a continued boundary's quality x min(1, seen / this)
    min_boundary_final_m: 10.0       # shorter boundaries after continuing are fragments: dropped
    kerb_inset_m: 0.12               # the road edge is the kerb stone's inner edge
    kerb_trim_m: 1.0                 # road outline this close to a kerb line is dropped
    dash_pattern:                    # a regular dash pattern and its irregularities (piece ends)
      min_dash_m: 1.5
      max_dash_m: 5.0
      min_gap_m: 2.0
      max_gap_m: 12.0
      regular_m: 0.5                 # dashes within this of the median are regular (two needed)
      irregular_m: 0.7               # a dash this much longer/shorter than the median: a piece end
      short_gap_m: 0.8               # a gap this much shorter than the median: a piece end
    angle_gates:
      stripes_parallel_deg: 15.0     # stripes of one zebra
      dash_join_deg: 12.0            # dashes of one divider
      boundary_turn_deg: 35.0        # a road outline turning more than this is cut (cars, shadows)
      line_join_deg: 25.0            # boundary pieces joined across a gap
      cut_direction_deg: 20.0        # a road-piece cut cuts lines this close to its direction
      along_heading_deg: 10.0        # dividers this close to the heading may pass under the rig
  uncertainty:
    pixel_noise_px: 1.0    # ridge/edge localisation noise, full-resolution pixels
    pitch_sigma_rad: 0.004
    yaw_sigma_rad: 0.003
    height_sigma_m: 0.02
    gap_b_per_m: 0.1        # across, per metre from evidence (extrapolated; interpolated a quarter); not calibrated
    end_b_m: 1.0
    extended_end_b_m: 0.3
    visible_end_b_m: 2.0     # a solid line's paint stops in seen ground
    piece_b_per_m: 0.05      # dividers with a free end: the map splits them per road piece, unseen on solid lines
    anchored_piece_b_per_m: 0.05  # ... with both ends anchored: per metre beyond
    piece_free_length_m: 0.0      # this length (shorter lines rarely hold a piece end)
    along_floor_b_m: 0.0     # least along-line b of an open line's vertex
    along_geometry: true     # the seeing camera's localisation also along open lines
    scale_pose_prior: true   # the pitch/yaw/height prior scaled by the factors below, which were
                             # fitted on drives whose rig never moves (docs/mapper.md, "Body motion")
    crossing_extent_b_m: 0.6 # crossings: where they end along their long axis (grown to the kerbs)
    crossing_end_b_m: 0.0    # dividers: an end at a zebra's edge (continue_to_crossing_m > 0)
    crossing_grown_b_per_m: 1.5  # crossings: per metre grown to the kerbs (stripes hidden) beyond
    crossing_grown_free_m: 1.0   # this much (the usual gap between the stripes and a kerb)
    crossing_open_end_b_m: 1.15  # crossings: per long-axis end that found no kerb within reach
    snr_reference: 20.0      # SNR of clean daylight paint
    contrast_reference: 60.0 # evidence dimmer than this (grey levels) localises worse
    edge_step_reference: 2.0 # road edges stepping less than this x the region threshold likewise
    unobserved_b_m: 2.0
    min_b_m: 0.045           # no vertex is placed better than the BEV grid allows (docs/mapper.md)
    max_b_m: 10.0
    # Scale factors on b, fitted on drives other than the ones scored (docs/mapper.md):
    calibration_factor: 0.042         # across dividers (and centerlines)
    boundary_calibration_factor: 0.54 # across boundaries
    along_calibration_factor: 0.95    # along open lines
    closed_calibration_factor: 0.26   # crossings (isotropic)
  streaming:
    enabled: true
    match_distance_m: 1.5
    process_noise_m: 0.05
    correlation: 0.5
    max_unseen_frames: 5
    confirm_frames: 5        # score x min(1, (k + 0.5) / 5.5) for an element seen k frames in a row
    bev_fusion: true         # the BEV remembered over frames, warped by the ego motion
    bev_decay: 0.9           # a remembered view's weight x this per 0.1 s
    bev_seen_weight: 0.3     # ... and x this where a camera sees the cell now
    piece_cuts: true         # road-piece cuts remembered over frames (docs/mapper.md)
    piece_cut_decay: 0.9     # a remembered cut's evidence x this per frame, +1 when found again
    piece_cut_min_evidence: 3.0  # a cut is made while its evidence is at least this
    piece_cut_match_m: 2.0   # findings this close along the road are the same cut
  score:                     # the score says how much of an element was seen (docs/mapper.md)
    seen_gap_m: 3.0          # interpolated farther than this from evidence: unseen (a dash gap's middle is not)
    seen_exponent: 1.0       # score = quality x seen fraction ^ this (0: quality alone)
    full_length_m: 10.0      # ... x min(1, length / this), open elements: short paint is often no
                             # lane line (arrows, stop lines, fragments; fitted on a calibration drive)
    edge_step_full: 2.0      # ... x clamp((step - 1) / (this - 1), 0, 1) for road edges found as the
                             # asphalt's outline, step = brightness step across it / the region threshold

service:
  rate_hz: 10.0              # at most this many maps per second: a set is mapped as soon as
                             # it is complete, one per 1/rate slot (12 Hz cameras -> 10 Hz)
  max_skew_ms: 60.0          # cameras of one set lie within this of its first camera
  set_wait_ms: 100.0         # an incomplete set is mapped this long (wall) after its first frame
  ego_max_age_ms: 200.0      # ego state older than the set by more than this: DEGRADED
  tracks_max_age_ms: 300.0   # tracks farther from the set than this are not masked (object_mask)
  health_period_s: 1.0

dds:
  domain_id: 0
  profiles_file: configs/dds/localhost.xml
  participant_profile: mapunc_localhost
  security_dir: ""           # DDS Security: a `mapunc security init` directory; "" = off (docs/deploy.md)
  naming: native             # native, or ros2: topic/type names as ROS 2 uses them (docs/dds.md)
