# The ego vehicle, in the global frame of the drive.
MessageHeader header  # frame_id "global"
Pose pose_global  # ego frame in the global frame
Vector3 velocity_mps  # global frame
float64 yaw_rate_rps
Vector3 acceleration_mps2  # global frame
