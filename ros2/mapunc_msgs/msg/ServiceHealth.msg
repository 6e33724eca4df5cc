# HealthState values (IDL enum HealthState: 4 bytes in CDR, hence int32)
int32 HEALTH_OK=0
int32 HEALTH_DEGRADED=1
int32 HEALTH_ERROR=2

MessageHeader header  # frame_id "" (no geometry); producer = service; 1 Hz
string<=32 service
int32 state
InputRate[<=16] inputs
uint64 outputs_published
uint64 deadline_misses  # output deadlines missed
float32 latency_p50_ms  # processing time per cycle
float32 latency_p99_ms
string<=256 last_error
