// The predictor engine (the service's logic without DDS): ego joins the agents, stale maps fall
// back.
#include "prediction/prediction_engine.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "tests/prediction/engine_fixtures.hpp"
#include "tests/support/shipped_config.hpp"

namespace mapunc::prediction {
namespace {

using namespace testing;
using mapunc::testing::ShippedEngineOptions;
using mapunc::testing::ShippedPredictorOptions;

PredictionEngine ShippedEngine() {
  return PredictionEngine(ShippedPredictorOptions(), ShippedEngineOptions());
}

TEST(PredictionEngine, PredictsEveryAgentAndTheEgoOnTheMap) {
  PredictionEngine engine = ShippedEngine();
  EngineOutput out;
  for (int k = 0; k < 25; ++k) {
    engine.OnEgo(Ego(k));
    engine.OnMap(Map(k), true);
    out = engine.OnTracks(Tracks(k));
  }
  EXPECT_TRUE(out.map_used);
  EXPECT_TRUE(out.map_uncertainty_used);
  EXPECT_FALSE(out.degraded);
  EXPECT_EQ(out.set.map_stamp_ns, kT0 + 24 * kStep);
  EXPECT_EQ(out.set.tracks_stamp_ns, kT0 + 24 * kStep);
  ASSERT_EQ(out.set.agents.size(), 3u);
  bool ego = false;
  for (const auto& a : out.set.agents) {
    ego |= a.agent_id == kEgoTrackId;
    ASSERT_EQ(a.modes.size(), 6u);
    double sum = 0.0;
    for (const auto& m : a.modes) sum += m.probability;
    EXPECT_NEAR(sum, 1.0, 1e-9);
    // Every mode ends ahead along the road, inside its two boundaries.
    const auto& end = a.modes.front().steps.back();
    const Eigen::Vector2d d = Eigen::Vector2d(end.x, end.y) - OnRoad(0, 0);
    const double lateral = -d.x() * std::sin(kRoadYaw) + d.y() * std::cos(kRoadYaw);
    EXPECT_LT(lateral, 1.75);
    EXPECT_GT(lateral, -5.25);
  }
  EXPECT_TRUE(ego);
}

TEST(PredictionEngine, MissingOrStaleMapFallsBackAndDegrades) {
  PredictionEngine engine = ShippedEngine();
  EngineOutput out = engine.OnTracks(Tracks(0));
  EXPECT_FALSE(out.map_used);
  EXPECT_TRUE(out.degraded);
  engine.OnMap(Map(1), true);
  out = engine.OnTracks(Tracks(1));
  EXPECT_TRUE(out.map_used);
  out = engine.OnTracks(Tracks(30));  // 2.9 s after the map
  EXPECT_FALSE(out.map_used);
  EXPECT_FALSE(out.map_uncertainty_used);
  EXPECT_NE(out.reason.find("stale"), std::string::npos);
  EXPECT_EQ(out.set.map_stamp_ns, 0);
  engine.OnMap(Map(31), false);  // an invalid map is not used either
  out = engine.OnTracks(Tracks(31));
  EXPECT_FALSE(out.map_used);
  EXPECT_EQ(engine.counters().maps_invalid, 1u);
}

TEST(PredictionEngine, AblationSwitchReportsNoUncertainty) {
  PredictorOptions o = ShippedPredictorOptions();
  o.use_map_uncertainty = false;
  PredictionEngine engine(o, ShippedEngineOptions());
  engine.OnMap(Map(0), true);
  const EngineOutput out = engine.OnTracks(Tracks(0));
  EXPECT_TRUE(out.map_used);
  EXPECT_FALSE(out.map_uncertainty_used);
}

TEST(PredictionEngine, NonFiniteInputsAreCountedAndSkipped) {
  PredictionEngine engine = ShippedEngine();
  EgoState bad = Ego(0);
  bad.vx_mps = std::numeric_limits<double>::quiet_NaN();
  engine.OnEgo(bad);
  EXPECT_EQ(engine.counters().ego_rejected, 1u);
  TrackedObjects t = Tracks(0);
  t.agents[0].x_m = std::numeric_limits<double>::infinity();
  const EngineOutput out = engine.OnTracks(t);
  EXPECT_EQ(out.set.agents.size(), 1u);
  EXPECT_EQ(engine.history_counters().rejected_non_finite, 1u);
}

// A replay restarted from its beginning (as after a crash, or --loop): the
// stamps go back 4.5 s, and the very next messages are predicted with the
// ego and every agent, instead of being refused as out of order.
TEST(PredictionEngine, StampsGoingBackStartTheHistoriesAfresh) {
  PredictionEngine engine = ShippedEngine();
  for (int k = 0; k < 45; ++k) {
    engine.OnEgo(Ego(k));
    engine.OnMap(Map(k), true);
    ASSERT_EQ(engine.OnTracks(Tracks(k)).set.agents.size(), 3u);
  }
  for (int k = 0; k < 5; ++k) {
    EXPECT_TRUE(engine.OnEgo(Ego(k)));
    engine.OnMap(Map(k), true);
    const EngineOutput out = engine.OnTracks(Tracks(k));
    EXPECT_FALSE(out.dropped);
    EXPECT_EQ(out.set.agents.size(), 3u) << "tick " << k << " after the restart";
    EXPECT_FALSE(out.degraded) << out.reason;
  }
  EXPECT_EQ(engine.counters().restarts, 2u);  // tracks and ego, once each
}

// Two ego states and two tracks messages stamped an hour ahead (a glitch):
// once the real stream returns, its histories are back and every agent and
// the ego are predicted as before.
TEST(PredictionEngine, AGlitchAnHourAheadIsUndoneWhenTheStreamReturns) {
  PredictionEngine engine = ShippedEngine();
  for (int k = 0; k < 25; ++k) {
    engine.OnEgo(Ego(k));
    engine.OnMap(Map(k), true);
    engine.OnTracks(Tracks(k));
  }
  constexpr int kHour = 36000;  // ticks of 0.1 s
  for (int k = kHour; k < kHour + 2; ++k) {
    engine.OnEgo(Ego(k));
    engine.OnTracks(Tracks(k));
  }
  for (int k = 25; k < 28; ++k) {
    EXPECT_TRUE(engine.OnEgo(Ego(k)));
    engine.OnMap(Map(k), true);
    const EngineOutput out = engine.OnTracks(Tracks(k));
    ASSERT_EQ(out.set.agents.size(), 3u) << "tick " << k;
    EXPECT_FALSE(out.degraded) << out.reason;
    // The restored histories hold the 2 s before the glitch, not a fresh start.
    prediction::AgentTrack t;
    ASSERT_TRUE(engine.TrackAt(5, kT0 + k * kStep, &t));
    EXPECT_EQ(static_cast<int>(t.history.size()), ShippedPredictorOptions().history_steps);
  }
  EXPECT_EQ(engine.counters().jumps, 2u);  // ego and tracks
  EXPECT_EQ(engine.counters().returns, 2u);
  EXPECT_EQ(engine.counters().restarts, 0u);
}

TEST(PredictionEngine, AMissingEgoIsDegradedNotOk) {
  PredictionEngine engine = ShippedEngine();
  engine.OnMap(Map(0), true);
  const EngineOutput out = engine.OnTracks(Tracks(0));  // no ego state ever
  EXPECT_TRUE(out.map_used);
  EXPECT_TRUE(out.degraded);
  EXPECT_NE(out.reason.find("no ego state"), std::string::npos) << out.reason;
  EXPECT_EQ(engine.counters().ego_missing, 1u);
}

TEST(PredictionEngine, WithoutAMapItIsThePredictorOnItsKinematicCandidatesAlone) {
  // The experiment's no_map row: the engine fed no map predicts every agent exactly as the
  // predictor does on an empty map.
  const PredictorOptions o = ShippedPredictorOptions();
  PredictionEngine engine(o, ShippedEngineOptions());
  EngineOutput out;
  for (int k = 0; k < 25; ++k) {
    engine.OnEgo(Ego(k));
    out = engine.OnTracks(Tracks(k));
  }
  EXPECT_FALSE(out.map_used);
  ASSERT_EQ(out.set.agents.size(), 3u);
  const GoalPredictor alone(o);
  for (const AgentPrediction& a : out.set.agents) {
    AgentTrack track;
    ASSERT_TRUE(engine.TrackAt(a.agent_id, kT0 + 24 * kStep, &track));
    const AgentPrediction b = alone.Predict(track, MapContext());
    ASSERT_EQ(a.modes.size(), b.modes.size());
    for (size_t m = 0; m < a.modes.size(); ++m) {
      EXPECT_EQ(a.modes[m].probability, b.modes[m].probability);
      EXPECT_EQ(a.modes[m].steps.back().x, b.modes[m].steps.back().x);
      EXPECT_EQ(a.modes[m].steps.back().y, b.modes[m].steps.back().y);
    }
  }
}

TEST(PredictionEngine, PredictingASubsetKeepsEveryHistoryGoing) {
  // Offline scoring predicts only the agents it scores; the others' histories still grow.
  PredictionEngine engine = ShippedEngine();
  const std::unordered_set<uint32_t> only{5u};
  for (int k = 0; k < 20; ++k) {
    engine.OnEgo(Ego(k));
    engine.OnMap(Map(k), true);
    const EngineOutput out = engine.OnTracks(Tracks(k), &only);
    ASSERT_EQ(out.set.agents.size(), 1u);
    EXPECT_EQ(out.set.agents[0].agent_id, 5u);
  }
  AgentTrack nine;
  ASSERT_TRUE(engine.TrackAt(9, kT0 + 19 * kStep, &nine));
  EXPECT_EQ(nine.history.size(), 20u);
  EXPECT_EQ(engine.OnTracks(Tracks(20)).set.agents.size(), 3u);
}

}  // namespace
}  // namespace mapunc::prediction
