// Lane paths against the kinematic hypothesis: a lane wins only where the agent's recent
// motion agrees with it and the map is sure of it.
#include <gtest/gtest.h>

#include <cmath>

#include "prediction/candidate_paths.hpp"
#include "prediction/goal_predictor.hpp"
#include "prediction/map_context.hpp"
#include "tests/prediction/test_maps.hpp"
#include "tests/support/shipped_config.hpp"

namespace mapunc::prediction {
namespace {

using mapunc::testing::ShippedPredictorOptions;
using testing::Line;
using testing::MakeMap;
using testing::StraightTrack;
using V = Eigen::Vector2d;

// A smooth bend to the left (radius 30 m, 3.3 m/s^2 at 10 m/s) starting at x = 10, after
// the given points.
std::vector<V> ThenBend(std::vector<V> pts) {
  for (int i = 1; i <= 30; ++i) {
    const double th = 0.04 * i;
    pts.push_back({10.0 + 30.0 * std::sin(th), 30.0 * (1.0 - std::cos(th))});
  }
  return pts;
}
// A lane that joins the agent's line (y = 0) from the left just behind it, runs along it
// and bends away ahead.
VectorMap JoiningLane(double b) {
  return MakeMap(
      {Line(1, MapClass::kCenterline, ThenBend({{-25, 5}, {-2, 0}, {10, 0}}), b, b, 80)});
}
// A lane along the agent's line that bends away ahead of it.
VectorMap BendingLane(double b) {
  return MakeMap({Line(1, MapClass::kCenterline, ThenBend({{-30, 0}, {10, 0}}), b, b, 80)});
}
// An agent that has driven straight along y = 0 at 10 m/s.
AgentTrack Agent() { return StraightTrack(1, AgentClass::kVehicle, 0, 0, 0, 10); }

const TrajectoryMode& MostProbable(const AgentPrediction& p) {
  size_t best = 0;
  for (size_t i = 1; i < p.modes.size(); ++i)
    if (p.modes[i].probability > p.modes[best].probability) best = i;
  return p.modes[best];
}

TEST(LanePaths, AWrongLaneTheAgentHasNotFollowedLosesToTheKinematicMode) {
  // The agent has driven straight along y = 0 for the last second; the lane only meets its
  // line at the agent (it was 1.7 m to the left 1 s ago, 0.2 rad off). The best mode goes on
  // straight, not round the lane's bend (y > 5).
  const PredictorOptions o = ShippedPredictorOptions();
  const AgentPrediction p =
      GoalPredictor(o).Predict(Agent(), MapContext::Build(JoiningLane(0.05), o));
  EXPECT_LT(std::abs(MostProbable(p).steps.back().y), 1.5);
}

TEST(LanePaths, ALaneTheAgentHasFollowedWinsWhenTheMapIsSureOfIt) {
  const PredictorOptions o = ShippedPredictorOptions();
  const AgentPrediction sure =
      GoalPredictor(o).Predict(Agent(), MapContext::Build(BendingLane(0.05), o));
  EXPECT_GT(MostProbable(sure).steps.back().y, 4.0);
}

TEST(LanePaths, ALaneTheMapIsUnsureOfLosesToTheKinematicMode) {
  // The same lane with b = 2 m: as vague as that, it explains the agent's motion
  // worse than its own kinematics do, and the best mode keeps its line.
  const PredictorOptions o = ShippedPredictorOptions();
  PredictorOptions no_unc = o;
  no_unc.use_map_uncertainty = false;
  const AgentPrediction unsure =
      GoalPredictor(o).Predict(Agent(), MapContext::Build(BendingLane(2.0), o));
  const AgentPrediction ignored =
      GoalPredictor(no_unc).Predict(Agent(), MapContext::Build(BendingLane(2.0), no_unc));
  EXPECT_LT(MostProbable(unsure).steps.back().y, MostProbable(ignored).steps.back().y - 2.0);
}

// The lane path of an agent that has driven straight along y = 0 at 10 m/s past a straight
// lane mapped at y = lane_y with scale b.
CandidatePath OnlyLanePath(double lane_y, double b, bool use_b,
                           double driver_offset_b_m = ShippedPredictorOptions().driver_offset_b_m) {
  PredictorOptions o = ShippedPredictorOptions();
  o.use_map_uncertainty = use_b;
  o.driver_offset_b_m = driver_offset_b_m;
  const MapContext ctx = MapContext::Build(
      MakeMap({Line(1, MapClass::kCenterline, {{-30, lane_y}, {80, lane_y}}, b, b)}), o);
  const MotionState m = EstimateMotion(Agent(), o);
  std::vector<CandidatePath> paths;
  AddLanePaths(m, AgentFrame(m.pose), ctx, ComputeReach(m, false, o), o, &paths);
  EXPECT_EQ(paths.size(), 1u);
  return paths.empty() ? CandidatePath{} : paths[0];
}

TEST(LanePaths, AnUnsureLaneTheAgentDrivesParallelToIsFollowedWhereTheAgentIs) {
  // The lane is mapped 0.8 m to the agent's right, to b = 0.8 m, and the agent has kept
  // 0.8 m left of it for the last second: the lane is where the agent drives, so its path
  // runs on along y = 0. Told b = 0 the path joins the mapped line ahead. (The driver has
  // no steady offset of its own here: the map's b alone explains the 0.8 m.)
  const CandidatePath unsure = OnlyLanePath(-0.8, 0.8, true, 0.0);
  const CandidatePath ignored = OnlyLanePath(-0.8, 0.8, false, 0.0);
  ASSERT_FALSE(unsure.st.empty());
  ASSERT_FALSE(ignored.st.empty());
  EXPECT_GT(unsure.st.back().p.y(), -0.25);
  EXPECT_LT(ignored.st.back().p.y(), -0.6);
  // And it fits the agent better than three independent 0.8 m errors would: its prior is
  // within a nat of the same lane mapped where the agent drives, to the same b.
  EXPECT_GT(unsure.base_score, OnlyLanePath(0.0, 0.8, true, 0.0).base_score - 1.0);
}

TEST(LanePaths, ADriverWhoKeepsBesideASureLaneIsFollowedWhereTheDriverIs) {
  // A true lane (b = 0) 1 m to the agent's right; the agent has kept 1 m left of it. A
  // driver's steady offset from the lane centre lets the lane path run on along the
  // agent's line; without it the path joins the mapped line ahead.
  const CandidatePath offset = OnlyLanePath(-1.0, 0.0, true, 0.5);
  const CandidatePath centred = OnlyLanePath(-1.0, 0.0, true, 0.0);
  ASSERT_FALSE(offset.st.empty());
  ASSERT_FALSE(centred.st.empty());
  EXPECT_GT(offset.st.back().p.y(), -0.25);
  EXPECT_LT(centred.st.back().p.y(), -0.8);
  // The offset is paid for once, by its prior: 1 m / 0.5 m = 2 nats, averaged over the
  // three poses like the rest of the match.
  EXPECT_GT(offset.base_score, centred.base_score);
  EXPECT_LT(offset.base_score, OnlyLanePath(0.0, 0.0, true, 0.5).base_score - 0.4);
}

TEST(LanePaths, PastTheLanesMappedEndThePathHandsOverToTheKinematics) {
  // A sure lane along the agent's line whose mapped part ends 10 m ahead, its last 5 m
  // turning 0.15 rad to the left (where an online map's line might stop at its range). Past
  // that end nothing says where the road goes: with the lateral spread growing there, the
  // path returns to the agent's own straight line within the horizon; without it, it runs on
  // along the lane's last direction.
  auto lane_path = [](double spread_per_m) {
    PredictorOptions o = ShippedPredictorOptions();
    o.lane_end_spread_per_m = spread_per_m;
    const MapContext ctx = MapContext::Build(
        MakeMap({Line(1, MapClass::kCenterline, {{-30, 0}, {5, 0}, {10, 0.75}}, 0.05, 0.05)}), o);
    const MotionState m = EstimateMotion(Agent(), o);
    std::vector<CandidatePath> paths;
    AddLanePaths(m, AgentFrame(m.pose), ctx, ComputeReach(m, false, o), o, &paths);
    EXPECT_EQ(paths.size(), 1u);
    return paths.empty() ? CandidatePath{} : paths[0];
  };
  const CandidatePath fading = lane_path(0.3), kept = lane_path(0.0);
  ASSERT_GT(fading.st.size(), 30u);
  ASSERT_EQ(fading.st.size(), kept.st.size());
  EXPECT_GT(kept.st.back().p.y(), 3.0);
  EXPECT_LT(std::abs(fading.st.back().p.y()), 1.0);
  // Up to the end the two are the same path.
  for (size_t k = 0; k < fading.st.size() && fading.st[k].s <= 10.0; ++k)
    EXPECT_NEAR(fading.st[k].p.y(), kept.st[k].p.y(), 1e-9) << "station " << k;
}

TEST(LanePaths, ALaneWhoseVerticesWiggleIsTravelledAsFarAsTheRoadRuns) {
  // A straight road mapped with vertices 2 m apart that alternate 0.4 m either side of
  // y = 0 (an online map's noise), to b = 1 m: the fused path runs nearly straight along
  // the agent's line. The wiggling polyline is 7.7 % longer than the road; the path's arc
  // length is the distance along its own points, so 25 m along it lie 25 m ahead.
  std::vector<V> zigzag;
  for (int i = -15; i <= 40; ++i) zigzag.push_back({2.0 * i, i % 2 == 0 ? 0.4 : -0.4});
  const PredictorOptions o = ShippedPredictorOptions();
  const MapContext ctx =
      MapContext::Build(MakeMap({Line(1, MapClass::kCenterline, zigzag, 1.0, 1.0)}), o);
  const MotionState m = EstimateMotion(Agent(), o);
  std::vector<CandidatePath> paths;
  AddLanePaths(m, AgentFrame(m.pose), ctx, ComputeReach(m, false, o), o, &paths);
  ASSERT_EQ(paths.size(), 1u);
  const CandidatePath& path = paths[0];
  ASSERT_GT(path.st.size(), 20u);
  for (size_t k = 1; k < path.st.size(); ++k)
    EXPECT_NEAR(path.st[k].s - path.st[k - 1].s, (path.st[k].p - path.st[k - 1].p).norm(), 1e-9)
        << "station " << k;
  EXPECT_NEAR(SampleAt(path, 25.0).p.x(), 25.0, 0.1);
}

TEST(LanePaths, ALanesPriorIsItsExistenceTimesItsMatchToTheRecentMotion) {
  // Two lanes alike but for their detection score: the surer one has the higher prior,
  // by log of the score ratio.
  PredictorOptions o = ShippedPredictorOptions();
  MapElement a = Line(1, MapClass::kCenterline, {{-30, 0}, {60, 0}}, 0.05, 0.05);
  MapElement b = a;
  b.score = 0.4;
  auto prior = [&](const MapElement& e) {
    const MapContext ctx = MapContext::Build(MakeMap({e}), o);
    const AgentTrack t = StraightTrack(1, AgentClass::kVehicle, 0, 0.2, 0, 10);
    const MotionState m = EstimateMotion(t, o);
    std::vector<CandidatePath> paths;
    AddLanePaths(m, AgentFrame(m.pose), ctx, ComputeReach(m, false, o), o, &paths);
    EXPECT_EQ(paths.size(), 1u);
    return paths.empty() ? 0.0 : paths[0].base_score;
  };
  EXPECT_NEAR(prior(a) - prior(b), std::log((1.0 + 1e-3) / (0.4 + 1e-3)), 1e-9);
}

}  // namespace
}  // namespace mapunc::prediction
