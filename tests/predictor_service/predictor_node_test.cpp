// Loopback test of mapunc-predictor's node over DDS (localhost profile):
// maps, ego states and tracks in; predictions and health out.
#include "predictor_service/predictor_node.hpp"

#include <gtest/gtest.h>

#include "prediction/goal_predictor.hpp"
#include "tests/predictor_service/predictor_world.hpp"

namespace mapunc::predictor_service {
namespace {

using namespace std::chrono_literals;
using namespace testing;

TEST(PredictorNode, LoopbackPredictionsStampedAndDegradedWithoutMap) {
  const PredictorServiceConfig c = Config(40);
  World w(c.dds);
  RunningNode run(c);
  ASSERT_TRUE(w.Handshake()) << "the node never predicted a handshake tick";

  for (int k = 0; k < 25; ++k) w.Tick(k, true);
  ASSERT_EQ(w.got.size(), 25u);  // one output per tracks message
  const msg::PredictedTrajectories& last = w.got.back();
  PredictionSet set;
  ASSERT_TRUE(dds::FromMsg(last, &set).ok());
  EXPECT_EQ(std::string(last.header().frame_id().c_str()), "global");
  ASSERT_EQ(last.header().input_stamps_ns().size(), 2u);
  EXPECT_EQ(last.header().input_stamps_ns()[1], last.header().stamp_ns());
  EXPECT_GE(last.header().input_stamps_ns()[0], kT0);  // a map stamp, not 0
  EXPECT_TRUE(last.map_used());
  EXPECT_TRUE(last.map_uncertainty_used());
  EXPECT_EQ(last.step_ns(), 100'000'000);
  ASSERT_EQ(set.agents.size(), 3u);  // two tracked vehicles and the ego
  int ego = 0;
  for (const auto& a : set.agents) {
    ego += a.agent_id == prediction::kEgoTrackId;
    ASSERT_EQ(a.modes.size(), 6u);
    for (const auto& m : a.modes) EXPECT_EQ(m.steps.size(), 30u);
  }
  EXPECT_EQ(ego, 1);

  // A corrupt tracks message is counted and skipped; the node carries on.
  w.Write(25, true, true);
  EXPECT_TRUE(w.DrainUntil([&] { return run.node.counters().rejected >= 1; }));
  w.Tick(26, true);
  EXPECT_FALSE(w.PredictedTracksOf(25));

  // The map stops: after max_map_age_s the kinematic fallback, health DEGRADED.
  w.got_health.clear();
  for (int k = 27; k < 50; ++k) w.Tick(k, false);
  const msg::PredictedTrajectories& stale = w.got.back();
  EXPECT_FALSE(stale.map_used());
  EXPECT_FALSE(stale.map_uncertainty_used());
  EXPECT_EQ(stale.header().input_stamps_ns()[0], 0);
  EXPECT_EQ(stale.agents().size(), 3u);
  EXPECT_TRUE(w.DrainUntil([&] {
    for (const auto& h : w.got_health)
      if (h.state() == msg::HEALTH_DEGRADED) return true;
    return false;
  })) << "no DEGRADED health after the map stopped";
  EXPECT_GT(run.node.counters().fallback, 0u);
}

}  // namespace
}  // namespace mapunc::predictor_service
