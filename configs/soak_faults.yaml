# The default fault plan of `mapunc soak` (docs/robustness.md, "Soak"): each kind once.
# Times are written for a soak of span_s seconds and scaled to --duration (lengths kept);
# every fault must end kFaultSettleS (5 s) before the next one or the end.
# Every key of a fault's kind is required and no other is accepted.
span_s: 300
faults:
  - kind: kill               # SIGKILL, restarted after restart_after_s (systemd Restart=)
    target: mapper           # mapper, predictor or bridge
    at_s: 30
    restart_after_s: 2.0
  - kind: stop               # SIGSTOP for duration_s, then SIGCONT: a stalled process
    target: predictor
    at_s: 70
    duration_s: 3.0
  - kind: restart_bridge     # the bridge killed and started at once: the drive from its beginning
    at_s: 110
  - kind: drop_camera        # the bridge leaves one camera out
    target: CAM_FRONT
    at_s: 150
    duration_s: 10.0
  - kind: corrupt            # the bridge sends bad samples (common/bad_samples.hpp)
    at_s: 190
    duration_s: 5.0
    images: truncated        # none, not_jpeg, truncated, huge_header, corrupt_middle
    tracks: nan_position     # none, nan_position, inf_velocity, huge_position, too_many_agents
  - kind: clock_jump         # every stamp the bridge sends shifted by jump_s, then back
    at_s: 230
    duration_s: 5.0
    jump_s: 3600.0
