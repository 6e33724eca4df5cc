MessageHeader header  # frame_id "global"; inputs: [map stamp, tracks stamp]
int64 step_ns  # 100 ms
bool map_used  # false: kinematic fallback (no or stale map)
bool map_uncertainty_used
AgentPrediction[<=1024] agents
