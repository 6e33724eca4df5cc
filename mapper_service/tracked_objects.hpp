// The tracks topic's boxes for the mapper's object mask (mapping/object_mask.hpp):
// the newest tracks message, moved to the camera set's stamp.
#pragma once

#include <cstdint>
#include <vector>

#include "common/agent_types.hpp"

namespace mapunc::mapper_service {

/// The tracked objects for the object mask of a set at `stamp_ns`: those of
/// `tracks` moved there by their velocity (the tracker runs at its own rate),
/// none when the tracks are farther than `max_age_ms` from it (a stale box
/// would mask ground the object has left) or none were received (stamp 0).
std::vector<AgentState> TracksAt(const TrackedObjects& tracks, int64_t stamp_ns, double max_age_ms);

}  // namespace mapunc::mapper_service
