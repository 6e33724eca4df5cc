#include "predictor_service/agent_bound.hpp"

#include <gtest/gtest.h>

#include "dds/adapters.hpp"
#include "prediction/ego_agent.hpp"

namespace mapunc::predictor_service {
namespace {

AgentPrediction At(uint32_t id, double x) {
  AgentPrediction a;
  a.agent_id = id;
  TrajectoryMode m;
  m.probability = 1.0;
  m.steps.push_back({x, 0.0, 0.1, 0.1});
  a.modes.push_back(m);
  return a;
}

// 1024 tracks and the ego exceed the contract's 1024 agents: the ego and the
// 1023 agents nearest it are kept, the cycle stays publishable.
TEST(AgentBound, TheEgoAndTheNearestAgentsAreKeptWithinTheBound) {
  PredictionSet set;
  set.step_s = 0.1;
  for (uint32_t id = 0; id < dds::kMaxAgents; ++id) set.agents.push_back(At(id, 1000.0 - id));
  set.agents.push_back(At(prediction::kEgoTrackId, 0.0));
  EXPECT_EQ(KeepWithinAgentBound(&set), 1u);
  ASSERT_EQ(set.agents.size(), dds::kMaxAgents);
  bool ego = false, farthest = false;
  for (const auto& a : set.agents) {
    ego |= a.agent_id == prediction::kEgoTrackId;
    farthest |= a.agent_id == 0;  // at x = 1000, the farthest
  }
  EXPECT_TRUE(ego);
  EXPECT_FALSE(farthest);
  msg::PredictedTrajectories out;
  EXPECT_TRUE(dds::ToMsg(set, true, &out).ok());
  // Within the bound nothing changes.
  const PredictionSet before = set;
  EXPECT_EQ(KeepWithinAgentBound(&set), 0u);
  EXPECT_EQ(set.agents.size(), before.agents.size());
}

}  // namespace
}  // namespace mapunc::predictor_service
