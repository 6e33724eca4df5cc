# A probabilistic vectorized map, in the ego frame of `ego_pose` (x forward,
# y left), covering range_x_m x range_y_m centred on the ego.
MessageHeader header  # frame_id "ego"; inputs: camera image stamps
Pose ego_pose  # ego frame in the global frame at header.stamp_ns
float32 range_x_m
float32 range_y_m
string<=32[<=8] class_names  # "divider", "ped_crossing", "boundary", "centerline"
MapElement[<=256] elements
bool valid  # false: produced without enough input (see health)
