float32 probability  # modes of one agent sum to 1
TrajectoryPoint[<=80] points  # points[k] at header.stamp_ns + (k + 1) * step_ns
