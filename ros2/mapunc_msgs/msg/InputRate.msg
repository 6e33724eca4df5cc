string<=64 topic
float32 rate_hz  # measured over the last report period
uint64 received
uint64 deadline_misses
uint64 samples_lost  # lost in DDS plus dropped from the service's full queue
uint64 rejected  # malformed or unusable samples skipped
RejectionCount[<=16] rejected_by_reason  # `rejected` split by reason
