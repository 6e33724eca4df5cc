// The predictions contract holds at most dds::kMaxAgents agents, the ego
// among them: 1024 tracks plus the ego must not cost the whole cycle.
#pragma once

#include <cstddef>

#include "common/agent_types.hpp"

namespace mapunc::predictor_service {

/// Leaves out the agents farthest from the ego (never the ego) beyond the
/// bound; returns how many were left out.
size_t KeepWithinAgentBound(PredictionSet* set);

}  // namespace mapunc::predictor_service
