# mapunc-predictor: goal-based multimodal trajectory prediction on the
# probabilistic vector map. Every key is required (no silent defaults).
dds:
  domain_id: 0
  profiles_file: configs/dds/localhost.xml
  participant_profile: mapunc_localhost
  security_dir: ""           # DDS Security: a `mapunc security init` directory; "" = off (docs/deploy.md)
  naming: native             # native, or ros2: topic/type names as ROS 2 uses them (docs/dds.md)

service:                     # one output per tracks message (10 Hz with the bridge)
  ego_track_id: 4294967295   # reserved track id of the ego vehicle (0xFFFFFFFF)
  predict_ego: true
  map_wait_ms: 200.0         # a tracks message is predicted when the next map arrives, or after
                             # this long (0: at once, with the map at hand)
  health_period_s: 1.0
  # Tracks / ego stamps that stop moving forward (docs/robustness.md, "Time"):
  max_stamp_back_s: 1.0      # further back than this: the source started again (a restarted or
                             # looped replay), histories start afresh; less: late, dropped
  max_stamp_ahead_s: 5.0     # further ahead than this: a new timeline (the next scene), taken at
                             # once; the old histories are kept ...
  new_timeline_confirm: 5    # ... for this many messages: a return to the old time (a glitch)
                             # restores them

predictor:
  history_steps: 20          # 2 s at 10 Hz
  future_steps: 30           # 3 s at 10 Hz
  step_s: 0.1
  num_modes: 6
  use_map_uncertainty: true  # false: b treated as zero, everything else identical
  max_map_age_s: 1.0         # older map: kinematic fallback, health DEGRADED
  goals:
    spacing_m: 1.0
    lane_search_radius_m: 4.0
    lane_max_heading_diff_rad: 0.9
    lane_connect_distance_m: 2.5
    map_radius_m: 80.0
  kinematics:
    max_accel_mps2: 3.0
    max_decel_mps2: 6.0
    max_lateral_accel_mps2: 4.0
    max_speed_mps: 25.0
    pedestrian_max_speed_mps: 3.0
    yaw_trend_s: 0.25        # yaw rate = 1 s mean + this x its rate of change (real tracks, docs)
    yaw_rate_persistence: 0.6  # share of it the kinematic arcs keep over 3 s: turns end (real tracks)
  scoring:
    accel_scale_mps2: 0.58         # maximum likelihood on real moving tracks (docs/predictor.md)
    brake_scale_mps2: 0.68         # below it; real tracks, as above
    yaw_rate_scale_rps: 0.053      # real tracks, as above
    heading_scale_rad: 0.3
    driver_lateral_b_m: 0.3        # a driver's wander about its own line, per pose
    driver_offset_b_m: 0.235       # its line's steady offset from the lane centre (real ego)
    lane_match_history_s: 1.0      # the lane is matched at the poses now, 0.5 s and 1 s ago
    kinematic_prior: 0.5           # against a lane that fits exactly; fitted on real-tracks-boston (docs)
    road_weight: 0.25          # weight of log P(path inside the road); see docs/predictor.md
    boundary_floor_b_m: 0.15
    road_probability_floor: 0.001
    kinematic_sigma0_m: 0.1
    kinematic_sigma_growth: 0.35
    lane_end_spread_per_m: 0.3     # past a lane's mapped end (real tracks, calibration drives; docs)
  stationary:                # vehicles: a mode that stays put, P = max_probability * exp(-v / scale)
    max_probability: 0.8
    speed_scale_mps: 0.3
  modes:
    selection: coverage      # coverage (discs holding the most mass) or greedy (NMS by score)
    nms_radius_m: 2.0
    probability_temperature: 1.0
  output_scale:
    b0_m: 0.1
    growth_mps: 0.3
