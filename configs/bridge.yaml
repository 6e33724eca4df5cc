# mapunc-bridge: replays a recorded drive in the nuScenes v1.0 layout onto DDS (docs/bridge.md).
# Every key is required; a missing, unknown or out-of-range key stops the service.
# Command-line flags (--dataroot, --version, --scene, --rate, --lockstep, --loop) override.
bridge:
  dataroot: data/default         # holds v1.0-*/, samples/, sweeps/, maps/expansion/ (relative: to the working directory)
  version: auto                  # v1.0-mini, v1.0-trainval, ...; auto: the only directory holding scene.json
  scenes: []                     # names to replay, in order; [] = all, in table order
  rate: 1.0                      # 1 real time, 2 twice as fast, 0 as fast as possible
  loop: false
  lockstep:
    enabled: false
    topic: mapunc/predictions    # the answer a cycle waits for: mapunc/predictions or mapunc/map
    timeout_s: 2.0               # then the cycle is counted as timed out and the replay goes on
  image_encoding: jpeg           # jpeg: the recorded file bytes; bgr8: decoded
  map_source: none               # none, or ground_truth: publish the GT map at 10 Hz on mapunc/map
  ground_truth:
    range_x_m: 60.0
    range_y_m: 30.0
    num_vertices: 20
    include_centerline: true
    centerline_resolution_m: 0.5
  tracks:
    rate_hz: 10.0                # ego state and tracks
    interpolation: cubic_hermite # or linear (trajdata's); see docs/drive.md
    max_gap_s: 1.0               # an annotation gap longer than this splits a track
  progress: auto                 # auto: bar on a terminal, log lines otherwise; bar, log, off
  log_interval_s: 5.0
  wait_for_subscribers_s: 0.0    # wait up to this for a reader on every camera topic
  health_period_s: 1.0
  rig_period_s: 1.0              # the camera rig again this often (replay time); 0: only when it changes

dds:
  domain_id: 0
  profiles_file: configs/dds/localhost.xml
  participant_profile: mapunc_localhost
  security_dir: ""           # DDS Security: a `mapunc security init` directory; "" = off (docs/deploy.md)
  naming: native             # native, or ros2: topic/type names as ROS 2 uses them (docs/dds.md)
