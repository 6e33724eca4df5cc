// The motion estimate from a track's history: the yaw rate, and its trend where the
// yaw rate is changing.
#include "prediction/motion_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "tests/support/shipped_config.hpp"

namespace mapunc::prediction {
namespace {

using mapunc::testing::ShippedPredictorOptions;

// A vehicle at 10 m/s whose heading at time t (s, 0 = now, negative in the past) is
// heading(t); 2 s of history at 10 Hz, positions integrated from the headings.
AgentTrack TrackWithHeading(const std::function<double(double)>& heading) {
  constexpr double kSpeed = 10.0, kDt = 0.1;
  AgentTrack t;
  t.id = 1;
  t.cls = AgentClass::kVehicle;
  double x = 0.0, y = 0.0;
  for (int k = -19; k <= 0; ++k) {
    const double yaw = heading(k * kDt);
    x += kSpeed * kDt * std::cos(yaw);
    y += kSpeed * kDt * std::sin(yaw);
    t.history.push_back({x, y, yaw, kSpeed * std::cos(yaw), kSpeed * std::sin(yaw)});
  }
  return t;
}

PredictorOptions WithTrend(double trend_s) {
  PredictorOptions o = ShippedPredictorOptions();
  o.yaw_trend_s = trend_s;
  return o;
}

TEST(MotionState, ASteadyTurnHasItsYawRateWithOrWithoutTheTrend) {
  const AgentTrack t = TrackWithHeading([](double s) { return 0.2 * s; });
  EXPECT_NEAR(EstimateMotion(t, WithTrend(0.0)).yaw_rate_rps, 0.2, 1e-9);
  EXPECT_NEAR(EstimateMotion(t, WithTrend(0.5)).yaw_rate_rps, 0.2, 1e-9);
}

TEST(MotionState, AYawRateThatGrowsIsCarriedForwardByItsTrend) {
  // Entering a curve: the yaw rate grew from 0 to 0.3 rad/s over the last second (0.3
  // rad/s^2). The mean over that second is 0.15; the trend carried 0.5 s adds 0.15.
  const AgentTrack t =
      TrackWithHeading([](double s) { return s < -1.0 ? 0.0 : 0.15 * (s + 1.0) * (s + 1.0); });
  EXPECT_NEAR(EstimateMotion(t, WithTrend(0.0)).yaw_rate_rps, 0.15, 1e-9);
  EXPECT_NEAR(EstimateMotion(t, WithTrend(0.5)).yaw_rate_rps, 0.30, 1e-6);
}

// Turns end: the kinematic arcs keep yaw_rate_persistence of the current yaw rate, on
// average over the horizon, and a lane path's kinematic pull the same.
TEST(MotionState, TheHorizonKeepsItsShareOfTheYawRate) {
  const AgentTrack t = TrackWithHeading([](double s) { return 0.2 * s; });
  PredictorOptions o = WithTrend(0.0);
  o.yaw_rate_persistence = 0.6;
  const MotionState m = EstimateMotion(t, o);
  EXPECT_NEAR(m.yaw_rate_rps, 0.2, 1e-9);
  EXPECT_NEAR(HorizonYawRate(m, o), 0.12, 1e-9);
  o.yaw_rate_persistence = 1.0;
  EXPECT_NEAR(HorizonYawRate(EstimateMotion(t, o), o), 0.2, 1e-9);
}

TEST(MotionState, AStandingAgentHasNoYawRateWhateverItsHeadingDoes) {
  AgentTrack t = TrackWithHeading([](double s) { return 0.5 * s * s; });
  for (auto& h : t.history) h.vx = h.vy = 0.0;
  const double kept_x = t.history.back().x, kept_y = t.history.back().y;
  for (auto& h : t.history) h.x = kept_x, h.y = kept_y;
  EXPECT_EQ(EstimateMotion(t, WithTrend(0.5)).yaw_rate_rps, 0.0);
  EXPECT_EQ(HorizonYawRate(EstimateMotion(t, WithTrend(0.5)), WithTrend(0.5)), 0.0);
}

}  // namespace
}  // namespace mapunc::prediction
