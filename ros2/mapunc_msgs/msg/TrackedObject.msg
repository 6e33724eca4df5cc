# ObjectClass values (IDL enum ObjectClass: 4 bytes in CDR, hence int32)
int32 OBJECT_VEHICLE=0
int32 OBJECT_PEDESTRIAN=1
int32 OBJECT_CYCLIST=2
int32 OBJECT_OTHER=3

uint32 track_id  # stable while the object is tracked
int32 object_class
Vector3 position_m  # box centre, global frame
float64 yaw_rad  # heading in the global frame
Vector3 velocity_mps  # global frame
Vector3 size_m  # length, width, height
float32 existence_probability
