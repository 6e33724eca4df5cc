#include "predictor_service/agent_bound.hpp"

#include <Eigen/Core>
#include <algorithm>

#include "dds/adapters.hpp"
#include "prediction/ego_agent.hpp"

namespace mapunc::predictor_service {

size_t KeepWithinAgentBound(PredictionSet* set) {
  if (set->agents.size() <= dds::kMaxAgents) return 0;
  Eigen::Vector2d centre(0.0, 0.0);
  for (const auto& a : set->agents)
    if (a.agent_id == prediction::kEgoTrackId && !a.modes.empty() && !a.modes[0].steps.empty())
      centre = {a.modes[0].steps[0].x, a.modes[0].steps[0].y};
  const auto distance = [&](const AgentPrediction& a) {
    if (a.agent_id == prediction::kEgoTrackId) return -1.0;  // always kept
    if (a.modes.empty() || a.modes[0].steps.empty()) return 1e300;
    return (Eigen::Vector2d(a.modes[0].steps[0].x, a.modes[0].steps[0].y) - centre).norm();
  };
  std::stable_sort(set->agents.begin(), set->agents.end(),
                   [&](const AgentPrediction& a, const AgentPrediction& b) {
                     return distance(a) < distance(b);
                   });
  const size_t over = set->agents.size() - dds::kMaxAgents;
  set->agents.resize(dds::kMaxAgents);
  return over;
}

}  // namespace mapunc::predictor_service
