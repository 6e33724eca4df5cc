# ObjectClass values (IDL enum ObjectClass: 4 bytes in CDR, hence int32)
int32 OBJECT_VEHICLE=0
int32 OBJECT_PEDESTRIAN=1
int32 OBJECT_CYCLIST=2
int32 OBJECT_OTHER=3

uint32 track_id
int32 object_class
TrajectoryMode[<=10] modes
