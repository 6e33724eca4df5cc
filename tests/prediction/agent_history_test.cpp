#include "prediction/agent_history.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mapunc::prediction {
namespace {

constexpr int64_t kStep = 100'000'000;

AgentState At(uint32_t id, double x, double y = 0.0, double vx = 10.0) {
  AgentState a;
  a.id = id;
  a.cls = AgentClass::kVehicle;
  a.x_m = x;
  a.y_m = y;
  a.vx_mps = vx;
  return a;
}

TrackedObjects Msg(int64_t k, std::vector<AgentState> agents) {
  return {k * kStep, std::move(agents)};
}

TEST(AgentHistory, BuildsTwentyStepsAtTenHertz) {
  AgentHistoryBuffer buf(20, 0.1);
  for (int k = 0; k < 30; ++k) buf.Update(Msg(k, {At(7, k * 1.0)}));
  AgentTrack t;
  ASSERT_TRUE(buf.TrackAt(7, 29 * kStep, &t));
  ASSERT_EQ(t.history.size(), 20u);
  EXPECT_DOUBLE_EQ(t.history.back().x, 29.0);
  EXPECT_DOUBLE_EQ(t.history.front().x, 10.0);
}

TEST(AgentHistory, NewTrackHasShortHistory) {
  AgentHistoryBuffer buf(20, 0.1);
  buf.Update(Msg(0, {At(1, 0.0)}));
  buf.Update(Msg(1, {At(1, 1.0), At(2, 50.0)}));
  const auto tracks = buf.TracksAt(1 * kStep);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].history.size(), 2u);
  EXPECT_EQ(tracks[1].history.size(), 1u);
}

TEST(AgentHistory, SkippedStepIsInterpolated) {
  AgentHistoryBuffer buf(20, 0.1);
  buf.Update(Msg(0, {At(1, 0.0)}));
  buf.Update(Msg(1, {At(1, 1.0)}));
  buf.Update(Msg(3, {At(1, 3.0)}));  // step 2 missing
  AgentTrack t;
  ASSERT_TRUE(buf.TrackAt(1, 3 * kStep, &t));
  ASSERT_EQ(t.history.size(), 4u);
  EXPECT_NEAR(t.history[2].x, 2.0, 1e-9);
}

TEST(AgentHistory, JumpRestartsTheHistory) {
  AgentHistoryBuffer buf(20, 0.1);
  for (int k = 0; k < 5; ++k) buf.Update(Msg(k, {At(1, k * 1.0)}));
  buf.Update(Msg(5, {At(1, 500.0)}));  // 495 m in 0.1 s: another object
  AgentTrack t;
  ASSERT_TRUE(buf.TrackAt(1, 5 * kStep, &t));
  EXPECT_EQ(t.history.size(), 1u);
  EXPECT_EQ(buf.counters().restarted_on_jump, 1u);
}

TEST(AgentHistory, VanishedAgentIsForgottenAndOutOfOrderIgnored) {
  AgentHistoryBuffer buf(20, 0.1, 1.0, 1.0);
  buf.Update(Msg(0, {At(1, 0.0), At(2, 10.0)}));
  for (int k = 1; k <= 15; ++k) buf.Update(Msg(k, {At(1, k * 1.0)}));
  EXPECT_EQ(buf.size(), 1u);
  EXPECT_EQ(buf.counters().forgotten, 1u);
  buf.Update(Msg(3, {At(1, 3.0)}));  // older than what we have
  EXPECT_EQ(buf.counters().rejected_out_of_order, 1u);
  AgentTrack t;
  EXPECT_FALSE(buf.TrackAt(2, 15 * kStep, &t));
  EXPECT_FALSE(buf.TrackAt(1, 14 * kStep, &t));  // not observed at that time
}

TEST(AgentHistory, NonFiniteStatesAreRejectedAndCounted) {
  AgentHistoryBuffer buf(20, 0.1);
  AgentState bad = At(3, 1.0);
  bad.yaw_rad = std::numeric_limits<double>::quiet_NaN();
  AgentState inf = At(4, 1.0);
  inf.vx_mps = std::numeric_limits<double>::infinity();
  buf.Update(Msg(0, {bad, inf, At(5, 0.0)}));
  EXPECT_EQ(buf.counters().rejected_non_finite, 2u);
  EXPECT_EQ(buf.TracksAt(0).size(), 1u);
}

TEST(AgentHistory, LongGapRestarts) {
  AgentHistoryBuffer buf(20, 0.1, 1.0, 5.0);
  buf.Update(Msg(0, {At(1, 0.0)}));
  buf.Update(Msg(1, {At(1, 1.0)}));
  buf.Update(Msg(30, {At(1, 30.0)}));  // 2.9 s later
  AgentTrack t;
  ASSERT_TRUE(buf.TrackAt(1, 30 * kStep, &t));
  EXPECT_EQ(t.history.size(), 1u);
  EXPECT_EQ(buf.counters().restarted_on_gap, 1u);
}

}  // namespace
}  // namespace mapunc::prediction
