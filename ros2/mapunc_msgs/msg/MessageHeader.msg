# Carried by every message: the data's own stamp, the frame its geometry is
# expressed in, and the stamps of the inputs it was computed from, so latency
# can be traced end to end.
int64 stamp_ns  # time the data refers to
int64 publish_time_ns  # wall clock when it was written
uint32 seq  # per-writer sequence number
string<=32 frame_id  # "ego", "global", "camera:<CHANNEL>"
string<=32 producer  # publishing service
int64[<=16] input_stamps_ns  # stamps of the inputs used
