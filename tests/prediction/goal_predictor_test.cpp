// Goals and modes on hand-built maps, and robustness on any input.
#include "prediction/goal_predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "prediction/candidate_paths.hpp"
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

std::vector<V> Arc(V centre, double r, double a0, double a1, int n = 12) {
  std::vector<V> pts;
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    pts.push_back(centre + r * V(std::cos(a), std::sin(a)));
  }
  return pts;
}

void ExpectWellFormed(const AgentPrediction& p, const PredictorOptions& o) {
  ASSERT_FALSE(p.modes.empty());
  double sum = 0.0;
  for (const auto& m : p.modes) {
    EXPECT_TRUE(std::isfinite(m.probability));
    EXPECT_GE(m.probability, 0.0);
    sum += m.probability;
    ASSERT_EQ(static_cast<int>(m.steps.size()), o.future_steps);
    for (const auto& s : m.steps) {
      ASSERT_TRUE(std::isfinite(s.x) && std::isfinite(s.y));
      ASSERT_TRUE(std::isfinite(s.b_x) && std::isfinite(s.b_y));
      EXPECT_GT(s.b_x, 0.0);
      EXPECT_GT(s.b_y, 0.0);
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

VectorMap StraightRoad(double boundary_b) {
  return MakeMap({
      Line(1, MapClass::kBoundary, {{-30, 1.75}, {60, 1.75}}, 0.05, boundary_b),
      Line(2, MapClass::kBoundary, {{-30, -5.25}, {60, -5.25}}, 0.05, boundary_b),
      Line(3, MapClass::kCenterline, {{-30, 0}, {60, 0}}, 0.05, 0.1),
      Line(4, MapClass::kCenterline, {{-30, -3.5}, {60, -3.5}}, 0.05, 0.1),
      Line(5, MapClass::kDivider, {{-30, -1.75}, {60, -1.75}}, 0.05, 0.1),
  });
}

TEST(GoalPredictor, StraightRoadGivesForwardModes) {
  PredictorOptions o = ShippedPredictorOptions();
  const MapContext ctx = MapContext::Build(StraightRoad(0.1), o);
  const GoalPredictor pred(o);
  const AgentPrediction p = pred.Predict(StraightTrack(1, AgentClass::kVehicle, 0, 0, 0, 10), ctx);
  ExpectWellFormed(p, o);
  ASSERT_EQ(static_cast<int>(p.modes.size()), o.num_modes);
  for (const auto& m : p.modes) {
    double prev_x = 0.0;
    for (const auto& s : m.steps) {
      EXPECT_GE(s.x, prev_x - 1e-9);  // never backwards
      prev_x = s.x;
      EXPECT_GT(s.y, -5.25);  // stays on the road
      EXPECT_LT(s.y, 1.75);
    }
    EXPECT_GT(m.steps.back().x, 10.0);
  }
}

TEST(GoalPredictor, ALaneEndingAtTheAgentContinuesAheadNotAlongTheMapAxis) {
  // A lane along -x that ends 0.5 m behind an agent driving along -x: the path past its
  // end runs on in the lane's direction (a degenerate first segment once sent it along +x,
  // i.e. backwards).
  PredictorOptions o = ShippedPredictorOptions();
  const MapContext ctx = MapContext::Build(
      MakeMap({Line(1, MapClass::kCenterline, {{30, 0}, {0.5, 0}}, 0.05, 0.1)}), o);
  const GoalPredictor pred(o);
  const AgentPrediction p = pred.Predict(StraightTrack(1, AgentClass::kVehicle, 0, 0, kPi, 3), ctx);
  ExpectWellFormed(p, o);
  for (const auto& m : p.modes) EXPECT_LT(m.steps.back().x, 0.0);
}

TEST(GoalPredictor, AnAgentPastALanesEndIsNotPutBackOntoIt) {
  // A waiting agent 3 m past the end of its lane: the lane's paths start where the agent
  // is (the lane's line extended), so no mode ends behind it; once they started at the
  // lane's end, 3 m back.
  PredictorOptions o = ShippedPredictorOptions();
  const MapContext ctx = MapContext::Build(
      MakeMap({Line(1, MapClass::kCenterline, {{-30, 0}, {-3, 0}}, 0.05, 0.1)}), o);
  const GoalPredictor pred(o);
  PredictionDebug debug;
  const AgentPrediction p =
      pred.Predict(StraightTrack(1, AgentClass::kVehicle, 0, 0, 0, 0.0), ctx, &debug);
  ExpectWellFormed(p, o);
  bool lane_path = false;
  for (auto kind : debug.kinds) lane_path |= kind == static_cast<int>(PathKind::kLane);
  EXPECT_TRUE(lane_path);
  for (const auto& m : p.modes) EXPECT_GT(m.steps.back().x, -0.5);
}

TEST(GoalPredictor, TJunctionGivesBothTurns) {
  // A stem road along +x meets a cross road along y; the far kerb blocks going straight.
  std::vector<V> left = Arc({0, 10}, 10, -kPi / 2, 0);
  left.push_back({10, 40});
  std::vector<V> right = Arc({0, -10}, 10, kPi / 2, 0);
  right.push_back({10, -40});
  VectorMap map = MakeMap({
      Line(1, MapClass::kBoundary, {{-40, 3.5}, {3, 3.5}, {3, 40}}, 0.05, 0.05),
      Line(2, MapClass::kBoundary, {{-40, -3.5}, {3, -3.5}, {3, -40}}, 0.05, 0.05),
      Line(3, MapClass::kBoundary, {{17, -40}, {17, 40}}, 0.05, 0.05),
      Line(4, MapClass::kCenterline, {{-40, 0}, {0, 0}}, 0.05, 0.05),
      Line(5, MapClass::kCenterline, left, 0.05, 0.05, 30),
      Line(6, MapClass::kCenterline, right, 0.05, 0.05, 30),
  });
  PredictorOptions o = ShippedPredictorOptions();
  const MapContext ctx = MapContext::Build(map, o);
  ASSERT_EQ(ctx.lanes().size(), 3u);
  EXPECT_EQ(ctx.lanes()[0].successors.size(), 2u);
  const GoalPredictor pred(o);
  const AgentPrediction p = pred.Predict(StraightTrack(1, AgentClass::kVehicle, -10, 0, 0, 6), ctx);
  ExpectWellFormed(p, o);
  // A mode has turned when it ends on a turning lane's arc (radius 10 m about (0, ±10)),
  // clear of the stem's centreline (y = 0).
  auto on_arc = [](const TrajectoryStep& e, double cy) {
    return std::abs(std::hypot(e.x, e.y - cy) - 10.0) < 0.5 && std::abs(e.y) > 1.5;
  };
  bool turned_left = false, turned_right = false;
  for (const auto& m : p.modes) {
    const auto& e = m.steps.back();
    if (on_arc(e, 10.0)) turned_left = true;
    if (on_arc(e, -10.0)) turned_right = true;
    EXPECT_LT(e.x, 17.0);  // nobody drives through the far kerb
  }
  EXPECT_TRUE(turned_left);
  EXPECT_TRUE(turned_right);
}

// modes.selection: coverage is the same predictor with another choice of modes: its first
// mode is greedy's, its probabilities are the mass each mode's disc adds (they sum to 1,
// highest first), and its modes stay on the road at a junction.
TEST(GoalPredictor, CoverageSelectionStartsWhereGreedyDoesAndKeepsItsModesOnTheRoad) {
  PredictorOptions greedy = ShippedPredictorOptions();
  greedy.mode_selection = ModeSelection::kGreedy;
  PredictorOptions cover = greedy;
  cover.mode_selection = ModeSelection::kCoverage;
  const VectorMap map = StraightRoad(0.1);
  const AgentTrack track = StraightTrack(1, AgentClass::kVehicle, 0, 0, 0, 8);
  const AgentPrediction g = GoalPredictor(greedy).Predict(track, MapContext::Build(map, greedy));
  const AgentPrediction c = GoalPredictor(cover).Predict(track, MapContext::Build(map, cover));
  ExpectWellFormed(g, greedy);
  ExpectWellFormed(c, cover);
  EXPECT_DOUBLE_EQ(c.modes[0].steps.back().x, g.modes[0].steps.back().x);
  EXPECT_DOUBLE_EQ(c.modes[0].steps.back().y, g.modes[0].steps.back().y);
  for (size_t i = 1; i < c.modes.size(); ++i) {
    EXPECT_LE(c.modes[i].probability, c.modes[0].probability + 1e-12);
    const auto& e = c.modes[i].steps.back();
    EXPECT_GT(e.y, -5.25);  // inside both kerbs
    EXPECT_LT(e.y, 1.75);
  }
  // Its probabilities are not the greedy ones' softmax: a disc holds its neighbours' mass.
  double diff = 0.0;
  for (size_t i = 0; i < c.modes.size(); ++i)
    diff += std::abs(c.modes[i].probability - g.modes[i].probability);
  EXPECT_GT(diff, 0.01);
}

// A wall across the road 15 m ahead of an agent doing 10 m/s.
int ModesPastWall(double wall_b, bool use_uncertainty) {
  PredictorOptions o = ShippedPredictorOptions();
  o.road_weight = 1.0;  // the road term at full weight, to see it act alone
  o.use_map_uncertainty = use_uncertainty;
  VectorMap map = MakeMap({Line(1, MapClass::kBoundary, {{15, -30}, {15, 30}}, wall_b, 0.05)});
  const MapContext ctx = MapContext::Build(map, o);
  const GoalPredictor pred(o);
  const AgentPrediction p = pred.Predict(StraightTrack(1, AgentClass::kVehicle, 0, 0, 0, 10), ctx);
  int past = 0;
  for (const auto& m : p.modes) past += m.steps.back().x > 15.0;
  return past;
}

TEST(GoalPredictor, UncertainBoundaryIsCrossedByModesCertainOneIsNot) {
  EXPECT_EQ(ModesPastWall(0.02, true), 0);
  EXPECT_GT(ModesPastWall(2.0, true), 0);
  EXPECT_LT(ModesPastWall(2.0, true), 6);  // the wall still holds some modes back
  EXPECT_GE(ModesPastWall(5.0, true), ModesPastWall(2.0, true));  // the less sure, the less
  // Without uncertainty the same unsure wall blocks like a certain one.
  EXPECT_EQ(ModesPastWall(5.0, false), 0);
}

// Road probability along a straight kinematic path of an agent at the origin
// heading +x, with one boundary element across or along it.
std::vector<double> LogRoadAlong(const VectorMap& map, double speed = 10.0, int arc = 2) {
  PredictorOptions o = ShippedPredictorOptions();
  const MapContext ctx = MapContext::Build(map, o);
  MotionState m;
  m.speed_mps = speed;
  const Reach reach = ComputeReach(m, false, o);
  std::vector<CandidatePath> paths;
  AddKinematicPaths(m, reach, o, &paths);
  CandidatePath& straight = paths[arc];  // 2: yaw-rate change 0, 0: -0.2 rad/s
  ScoreRoad(AgentFrame(m.pose), ctx, o, &straight);
  std::vector<double> out;
  for (const Station& st : straight.st) out.push_back(st.log_road);
  return out;
}

TEST(ScoreRoad, EachBoundaryCountsOnItsOwnNotThroughTheOthersSide) {
  // An unsure, low-confidence line across the road at x = 8 and a sure road
  // edge parallel to the path 6 m to the right. Crossing the first must not
  // make the second count as crossed: the path stays 6 m inside the sure edge.
  MapElement across = Line(1, MapClass::kBoundary, {{8, -10}, {8, 10}}, 0.2, 0.2);
  across.score = 0.3;
  const VectorMap map =
      MakeMap({across, Line(2, MapClass::kBoundary, {{-10, -6}, {60, -6}}, 0.2, 0.2)});
  const std::vector<double> lr = LogRoadAlong(map);
  // Far past the weak line: log(1 - c) with c = 0.3 x its class probability, no lower.
  const double c = 0.3 * across.class_probs[static_cast<int>(MapClass::kBoundary)];
  EXPECT_NEAR(lr.back(), std::log(1.0 - c), 0.02);
}

TEST(ScoreRoad, BoundaryUnderTheAgentIsConditionedOnItBeingOnTheRoad) {
  // The map puts a sure-looking boundary right under the agent, along its path.
  // The agent is on the road, so the path along that line is not blocked; one
  // turning across it would be.
  const VectorMap map =
      MakeMap({Line(1, MapClass::kBoundary, {{-10, -0.1}, {60, -0.1}}, 0.3, 0.3)});
  EXPECT_NEAR(LogRoadAlong(map).back(), 0.0, 1e-9);  // unconditioned: P = F(0.1 m; 0.45 m) = 0.6
  EXPECT_LT(LogRoadAlong(map, 10.0, 0).back(), std::log(0.05));  // turning right across it
}

TEST(ScoreRoad, CrossedBoundaryKeepsBlockingFarBeyondTheRaster) {
  // A sure wall at x = 5: a path 30 m past it is blocked as much as one 4 m past.
  const VectorMap map = MakeMap({Line(1, MapClass::kBoundary, {{5, -30}, {5, 30}}, 0.3, 0.3)});
  const std::vector<double> lr = LogRoadAlong(map, 12.0);
  PredictorOptions o = ShippedPredictorOptions();
  EXPECT_NEAR(lr.back(), std::log(o.road_probability_floor), 1e-9);
}

TEST(GoalPredictor, AblationIsTheSamePredictorWithZeroScales) {
  VectorMap unsure = StraightRoad(1.5);
  VectorMap zeroed = unsure;
  for (auto& e : zeroed.elements)
    for (auto& v : e.vertices) v.b_x = v.b_y = 0.0;
  PredictorOptions with = ShippedPredictorOptions();
  with.road_weight = 1.0;
  PredictorOptions without = with;
  without.use_map_uncertainty = false;
  // On a lane, nearly along it: followed when the lane is sure (b = 0), not when b = 1.5 m.
  const auto track = StraightTrack(1, AgentClass::kVehicle, 0, -0.05, 0.05, 8);
  const AgentPrediction a =
      GoalPredictor(without).Predict(track, MapContext::Build(unsure, without));
  const AgentPrediction b = GoalPredictor(with).Predict(track, MapContext::Build(zeroed, with));
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (size_t i = 0; i < a.modes.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.modes[i].probability, b.modes[i].probability);
    for (size_t k = 0; k < a.modes[i].steps.size(); ++k) {
      EXPECT_DOUBLE_EQ(a.modes[i].steps[k].x, b.modes[i].steps[k].x);
      EXPECT_DOUBLE_EQ(a.modes[i].steps[k].y, b.modes[i].steps[k].y);
    }
  }
  // ...and the uncertainty does change the answer when it is used: where the modes end or
  // how probable they are (coverage's probabilities are the mass each mode's disc holds,
  // which the boundaries' b moves even where the modes stay).
  const AgentPrediction c = GoalPredictor(with).Predict(track, MapContext::Build(unsure, with));
  ASSERT_EQ(a.modes.size(), c.modes.size());
  double diff = 0.0;
  for (size_t i = 0; i < a.modes.size(); ++i)
    diff += std::abs(a.modes[i].steps.back().y - c.modes[i].steps.back().y) +
            std::abs(a.modes[i].steps.back().x - c.modes[i].steps.back().x) +
            std::abs(a.modes[i].probability - c.modes[i].probability);
  EXPECT_GT(diff, 0.02);
}

TEST(GoalPredictor, UncertainLanePullsLess) {
  // The agent drives 1.2 m left of a mapped centerline, parallel to it. Map-free
  // goals are made unlikely so the lane's own modes are compared, and the driver is
  // given no steady offset of its own (LanePaths has that case) so the map's b alone
  // decides where the lane path runs.
  auto lateral_end = [](double lane_b) {
    PredictorOptions o = ShippedPredictorOptions();
    o.kinematic_prior = 1e-4;
    o.driver_offset_b_m = 0.0;
    VectorMap map = MakeMap({Line(1, MapClass::kCenterline, {{-30, 0}, {60, 0}}, lane_b, lane_b)});
    const auto track = StraightTrack(1, AgentClass::kVehicle, 0, 1.2, 0, 10);
    const AgentPrediction p = GoalPredictor(o).Predict(track, MapContext::Build(map, o));
    size_t best = 0;
    for (size_t i = 1; i < p.modes.size(); ++i)
      if (p.modes[i].probability > p.modes[best].probability) best = i;
    return p.modes[best].steps.back().y;
  };
  const double sure = lateral_end(0.02), unsure = lateral_end(2.0);
  EXPECT_LT(sure, 0.2);    // pulled onto the lane
  EXPECT_GT(unsure, 0.4);  // keeps much of its own line
}

TEST(GoalPredictor, BrakingIsCheaperThanAcceleratingWhenItsScaleIsWider) {
  // Straight lane, 10 m/s, no acceleration: the modes spread around 30 m; with a
  // wider braking scale they reach shorter, with a wider acceleration scale longer.
  auto ends = [](double accel_scale, double brake_scale) {
    PredictorOptions o = ShippedPredictorOptions();
    o.accel_scale_mps2 = accel_scale;
    o.brake_scale_mps2 = brake_scale;
    const auto p = GoalPredictor(o).Predict(StraightTrack(1, AgentClass::kVehicle, 0, 0, 0, 10),
                                            MapContext::Build(StraightRoad(0.1), o));
    double lo = 1e9, hi = -1e9;
    for (const auto& m : p.modes) {
      lo = std::min(lo, m.steps.back().x);
      hi = std::max(hi, m.steps.back().x);
    }
    return std::make_pair(lo, hi);
  };
  const auto sym = ends(1.0, 1.0), brake = ends(1.0, 3.0), accel = ends(3.0, 1.0);
  EXPECT_LT(brake.first, sym.first - 1.0);
  EXPECT_GT(accel.second, sym.second + 1.0);
}

TEST(GoalPredictor, OutputScaleGrowsWithTimeAndMapUncertainty) {
  auto end_b = [](double lane_b, int step) {
    PredictorOptions o = ShippedPredictorOptions();
    VectorMap map = MakeMap({Line(1, MapClass::kCenterline, {{-30, 0}, {60, 0}}, lane_b, lane_b)});
    const auto p = GoalPredictor(o).Predict(StraightTrack(1, AgentClass::kVehicle, 0, 0, 0, 10),
                                            MapContext::Build(map, o));
    return p.modes[0].steps[step].b_y;
  };
  EXPECT_LT(end_b(0.1, 0), end_b(0.1, 29));
  // (A lane as unsure as 1 m loses to the kinematic mode, whose scale has no map term.)
  EXPECT_LT(end_b(0.1, 29), end_b(0.3, 29));
}

TEST(GoalPredictor, PedestrianModesStayAtWalkingSpeed) {
  PredictorOptions o = ShippedPredictorOptions();
  const auto p = GoalPredictor(o).Predict(StraightTrack(3, AgentClass::kPedestrian, 5, 5, 1.0, 1.4),
                                          MapContext::Build(StraightRoad(0.1), o));
  ExpectWellFormed(p, o);
  for (const auto& m : p.modes) {
    const double d = std::hypot(m.steps.back().x - 5, m.steps.back().y - 5);
    EXPECT_LE(d, o.pedestrian_max_speed_mps * 3.0 + 1e-6);
  }
}

TEST(GoalPredictor, AParkedCarWithJitteryVelocityGetsAStationaryMode) {
  // A parked car: its boxes do not move, but its track reports 0.1 m/s. One mode stays put,
  // and it is likely; braking from 0.1 m/s alone would never end exactly where it stands.
  PredictorOptions o = ShippedPredictorOptions();
  AgentTrack t = StraightTrack(1, AgentClass::kVehicle, 4, 2, 0.3, 0.0);
  for (auto& h : t.history) h.vx = 0.1 * std::cos(0.3), h.vy = 0.1 * std::sin(0.3);
  const AgentPrediction p = GoalPredictor(o).Predict(t, MapContext::Build(StraightRoad(0.1), o));
  ExpectWellFormed(p, o);
  double stay_p = 0.0;
  for (const auto& m : p.modes) {
    double moved = 0.0;
    for (const auto& s : m.steps) moved = std::max(moved, std::hypot(s.x - 4, s.y - 2));
    if (moved < 0.05) stay_p += m.probability;
  }
  EXPECT_GT(stay_p, 0.2);
}

TEST(GoalPredictor, AMovingCarGetsNoStationaryMode) {
  PredictorOptions o = ShippedPredictorOptions();
  const AgentPrediction p = GoalPredictor(o).Predict(
      StraightTrack(1, AgentClass::kVehicle, 0, 0, 0, 8), MapContext::Build(StraightRoad(0.1), o));
  for (const auto& m : p.modes) EXPECT_GT(m.steps.back().x, 5.0);
}

TEST(GoalPredictor, NoMapFallsBackToKinematics) {
  PredictorOptions o = ShippedPredictorOptions();
  const GoalPredictor pred(o);
  const auto set =
      pred.PredictAll({StraightTrack(1, AgentClass::kVehicle, 0, 0, 0.5, 10)}, nullptr, 7);
  ASSERT_EQ(set.agents.size(), 1u);
  EXPECT_EQ(set.map_stamp_ns, 0);
  ExpectWellFormed(set.agents[0], o);
  // The most probable mode goes straight on at about the current speed.
  const auto& m = set.agents[0].modes[0];
  EXPECT_NEAR(std::atan2(m.steps.back().y, m.steps.back().x), 0.5, 0.1);
}

// Turns end: a car that has been turning at 0.2 rad/s is predicted, without a map, to
// keep yaw_rate_persistence of that rate on average over the 3 s. Its most probable
// mode ends where that arc does: seen from the car, at half the heading change.
TEST(GoalPredictor, ATurningCarIsPredictedToKeepItsShareOfTheYawRate) {
  constexpr double kRate = 0.2, kSpeed = 10.0, kDt = 0.1;
  AgentTrack t;
  t.id = 1;
  t.cls = AgentClass::kVehicle;
  double x = 0.0, y = 0.0;
  for (int k = 0; k >= -19; --k) {  // backwards from the current pose at the origin
    const double yaw = kRate * k * kDt;
    t.history.insert(t.history.begin(),
                     {x, y, yaw, kSpeed * std::cos(yaw), kSpeed * std::sin(yaw)});
    x -= kSpeed * kDt * std::cos(yaw);
    y -= kSpeed * kDt * std::sin(yaw);
  }
  for (double keep : {0.6, 1.0}) {
    PredictorOptions o = ShippedPredictorOptions();
    o.yaw_rate_persistence = keep;
    const auto set = GoalPredictor(o).PredictAll({t}, nullptr, 7);
    ASSERT_EQ(set.agents.size(), 1u);
    const auto& end = set.agents[0].modes[0].steps.back();
    EXPECT_NEAR(std::atan2(end.y, end.x), 0.5 * keep * kRate * 3.0, 0.03) << "keep " << keep;
  }
}

TEST(GoalPredictor, NeverNaNOnAnyInput) {
  PredictorOptions o = ShippedPredictorOptions();
  const GoalPredictor pred(o);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-40, 40), b(0, 3), yaw(-kPi, kPi), sp(0, 20);
  // A random 100-element map with degenerate and NaN elements among them.
  std::vector<MapElement> els;
  for (int i = 0; i < 100; ++i) {
    const V a(u(rng), u(rng)), c(u(rng), u(rng));
    els.push_back(Line(i, static_cast<MapClass>(i % 4), {a, (a + c) / 2, c}, b(rng), b(rng)));
  }
  els.push_back(Line(200, MapClass::kBoundary, {{3, 3}, {3, 3}}, 0, 0));    // zero length
  els.push_back(Line(201, MapClass::kCenterline, {{5, 5}, {5, 5}}, 0, 0));  // zero length
  MapElement nan_el = Line(202, MapClass::kBoundary, {{0, 0}, {9, 0}}, 1, 1);
  nan_el.vertices[4].y = std::numeric_limits<double>::quiet_NaN();
  els.push_back(nan_el);
  MapElement empty_el;
  empty_el.class_probs = {0, 0, 1, 0};
  els.push_back(empty_el);
  const VectorMap map = MakeMap(els, {3, -2, 0.7});
  const MapContext ctx = MapContext::Build(map, o);
  EXPECT_EQ(ctx.counters().rejected_non_finite, 1);
  EXPECT_GE(ctx.counters().degenerate, 3);
  std::vector<AgentTrack> tracks;
  for (int i = 0; i < 500; ++i)
    tracks.push_back(StraightTrack(i, static_cast<AgentClass>(i % 4), u(rng), u(rng), yaw(rng),
                                   i % 7 == 0 ? 0.0 : sp(rng), 1 + i % 20));
  const MapContext empty = MapContext::Build(MakeMap({}), o);
  for (const MapContext* c : {&ctx, &empty}) {
    const PredictionSet set = pred.PredictAll(tracks, c, 1);
    ASSERT_EQ(set.agents.size(), tracks.size());
    for (const auto& a : set.agents) ExpectWellFormed(a, o);
  }
  // One agent, one history step.
  const auto one =
      pred.PredictAll({StraightTrack(9, AgentClass::kCyclist, 0, 0, 0, 4, 1)}, &ctx, 1);
  ASSERT_EQ(one.agents.size(), 1u);
  ExpectWellFormed(one.agents[0], o);
  // An agent with no history yields no modes rather than garbage.
  AgentTrack none;
  EXPECT_TRUE(pred.Predict(none, ctx).modes.empty());
}

TEST(CenterlineDerivation, MidwayBetweenDividersWithCarriedUncertainty) {
  PredictorOptions o = ShippedPredictorOptions();
  VectorMap map = MakeMap({
      Line(1, MapClass::kDivider, {{0, 0}, {30, 0}}, 0.2, 0.4),
      Line(2, MapClass::kBoundary, {{0, 3.5}, {30, 3.5}}, 0.2, 1.0),
  });
  const MapContext ctx = MapContext::Build(map, o);
  ASSERT_EQ(ctx.lanes().size(), 2u);  // one centerline, both directions
  EXPECT_EQ(ctx.counters().derived_centerlines, 2);
  for (const Lane& l : ctx.lanes()) {
    EXPECT_TRUE(l.derived);
    for (const auto& p : l.pts) {
      EXPECT_NEAR(p.p.y(), 1.75, 1e-6);
      EXPECT_NEAR(p.cov.yy, (2 * 0.4 * 0.4 + 2 * 1.0 * 1.0) / 4, 1e-6);
    }
  }
}

TEST(CenterlineDerivation, ACornerGivesALaneThatNeverTurnsBack) {
  // An L-shaped kerb and the lane line 3.5 m inside it: midpoints cast from the kerb's
  // vertices near the corner fall behind those before them (the inner offset of a corner
  // loops); a lane that turns back would send modes backwards.
  PredictorOptions o = ShippedPredictorOptions();
  VectorMap map = MakeMap({
      Line(1, MapClass::kBoundary, {{0, 0}, {20, 0}, {20, 20}}, 0.1, 0.1),
      Line(2, MapClass::kDivider, {{0, 3.5}, {16.5, 3.5}, {16.5, 20}}, 0.1, 0.1),
  });
  const MapContext ctx = MapContext::Build(map, o);
  ASSERT_FALSE(ctx.lanes().empty());
  for (const Lane& l : ctx.lanes()) {
    for (size_t k = 2; k < l.pts.size(); ++k) {
      const V d0 = l.pts[k - 1].p - l.pts[k - 2].p, d1 = l.pts[k].p - l.pts[k - 1].p;
      EXPECT_GT(d0.dot(d1), 0.0) << "lane turns back at vertex " << k << " ("
                                 << l.pts[k - 1].p.transpose() << ")";
    }
  }
}

}  // namespace
}  // namespace mapunc::prediction
