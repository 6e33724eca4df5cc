#include "metrics/prediction_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace mapunc::metrics {
namespace {

std::vector<Eigen::Vector2d> StraightTruth() {
  std::vector<Eigen::Vector2d> t;
  for (int k = 1; k <= 30; ++k) t.emplace_back(1.0 * k, 0.0);
  return t;
}

TrajectoryMode Mode(double prob, const std::function<Eigen::Vector2d(int)>& at) {
  TrajectoryMode m;
  m.probability = prob;
  for (int k = 1; k <= 30; ++k) {
    const Eigen::Vector2d p = at(k);
    m.steps.push_back({p.x(), p.y(), 0.1, 0.1});
  }
  return m;
}

TEST(ScoreTrajectory, BestModeIsChosenByFinalDisplacementNotByAde) {
  // Mode 0: 1.5 m to the side all along (ADE 1.5, FDE 1.5).
  // Mode 1: right at the end but up to 4 m off in the middle (a tent, 0 at k = 0 and k = 30,
  // 4 m at k = 15): worse ADE than mode 0 (1.5 m), but the best FDE.
  const auto truth = StraightTruth();
  const TrajectoryMode side = Mode(0.7, [](int k) { return Eigen::Vector2d(k, 1.5); });
  const TrajectoryMode tent =
      Mode(0.3, [](int k) { return Eigen::Vector2d(k, 4.0 * (1.0 - std::abs(k - 15) / 15.0)); });
  double tent_ade = 0.0;
  for (int k = 1; k <= 30; ++k) tent_ade += 4.0 * (1.0 - std::abs(k - 15) / 15.0);
  tent_ade /= 30.0;
  ASSERT_GT(tent_ade, 1.9);  // HiVT reports this larger ADE, not the smaller one of mode 0
  const auto s = ScoreTrajectory({side, tent}, truth);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->best_mode, 1);
  EXPECT_NEAR(s->min_fde, 0.0, 1e-12);
  EXPECT_NEAR(s->min_ade, tent_ade, 1e-12);
  EXPECT_FALSE(s->miss);
}

TEST(ScoreTrajectory, MissWhenBestEndpointIsBeyondTwoMetres) {
  const auto truth = StraightTruth();
  const auto far = Mode(0.5, [](int k) { return Eigen::Vector2d(k, 0.1 * k); });  // FDE 3.0
  const auto near = Mode(0.5, [](int k) { return Eigen::Vector2d(k + 2.1 * k / 30.0, 0); });
  const auto s = ScoreTrajectory({far, near}, truth);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->best_mode, 1);
  EXPECT_NEAR(s->min_fde, 2.1, 1e-12);
  EXPECT_TRUE(s->miss);
  const auto ok = ScoreTrajectory({far, near}, truth, 2.5);
  EXPECT_FALSE(ok->miss);
}

TEST(ScoreTrajectory, OnlyTheSixMostProbableModesCount) {
  const auto truth = StraightTruth();
  std::vector<TrajectoryMode> modes;
  for (int m = 0; m < 6; ++m)
    modes.push_back(Mode(0.15, [m](int k) { return Eigen::Vector2d(k, 3.0 + m); }));
  modes.push_back(
      Mode(0.1, [](int k) { return Eigen::Vector2d(k, 0.0); }));  // perfect, least likely
  const auto six = ScoreTrajectory(modes, truth);
  ASSERT_TRUE(six.has_value());
  EXPECT_EQ(six->best_mode, 0);
  EXPECT_NEAR(six->min_fde, 3.0, 1e-12);
  const auto all = ScoreTrajectory(modes, truth, 2.0, 7);
  EXPECT_EQ(all->best_mode, 6);
  EXPECT_NEAR(all->min_fde, 0.0, 1e-12);
}

TEST(ScoreTrajectory, ShortOrNonFiniteModesAreIgnored) {
  const auto truth = StraightTruth();
  TrajectoryMode short_mode = Mode(0.5, [](int k) { return Eigen::Vector2d(k, 0); });
  short_mode.steps.resize(10);
  TrajectoryMode nan_mode = Mode(0.5, [](int k) { return Eigen::Vector2d(k, 0); });
  nan_mode.steps[4].x = std::nan("");
  EXPECT_FALSE(ScoreTrajectory({short_mode, nan_mode}, truth).has_value());
  const auto good = Mode(0.5, [](int k) { return Eigen::Vector2d(k, 1.0); });
  const auto s = ScoreTrajectory({short_mode, nan_mode, good}, truth);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->best_mode, 2);
  EXPECT_NEAR(s->min_ade, 1.0, 1e-12);
}

TEST(PredictionScorer, AggregatesOverallPerClassAndEgoApart) {
  PredictionScorer scorer;
  const auto truth = StraightTruth();
  AgentPrediction car{
      1, AgentClass::kVehicle, {Mode(1.0, [](int k) { return Eigen::Vector2d(k, 1.0); })}};
  AgentPrediction ped{
      2, AgentClass::kPedestrian, {Mode(1.0, [](int k) { return Eigen::Vector2d(k, 3.0); })}};
  AgentPrediction ego{
      0, AgentClass::kVehicle, {Mode(1.0, [](int k) { return Eigen::Vector2d(k, 0.5); })}};
  EXPECT_TRUE(scorer.Add(car, truth));
  EXPECT_TRUE(scorer.Add(ped, truth));
  EXPECT_TRUE(scorer.Add(ego, truth, /*is_ego=*/true));
  EXPECT_FALSE(scorer.Add(AgentPrediction{3, AgentClass::kVehicle, {}}, truth));
  const PredictionReport r = scorer.Report();
  EXPECT_EQ(r.overall.count, 2);
  EXPECT_NEAR(r.overall.min_ade, 2.0, 1e-12);
  EXPECT_NEAR(r.overall.min_fde, 2.0, 1e-12);
  EXPECT_NEAR(r.overall.miss_rate, 0.5, 1e-12);
  EXPECT_EQ(r.by_class[static_cast<int>(AgentClass::kVehicle)].count, 1);
  EXPECT_NEAR(r.by_class[static_cast<int>(AgentClass::kPedestrian)].min_fde, 3.0, 1e-12);
  EXPECT_EQ(r.ego.count, 1);
  EXPECT_NEAR(r.ego.min_fde, 0.5, 1e-12);
  EXPECT_EQ(r.unscorable, 1);
  const nlohmann::json j = ToJson(r);
  EXPECT_NEAR(j["MR"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(j["by_class"]["pedestrian"]["count"].get<int>(), 1);
  EXPECT_NEAR(j["ego"]["minADE"].get<double>(), 0.5, 1e-12);
  EXPECT_TRUE(j["by_class"].find("cyclist") == j["by_class"].end());
}

TEST(PredictionScorer, EmptyReportHasNullFigures) {
  const nlohmann::json j = ToJson(PredictionScorer().Report());
  EXPECT_EQ(j["count"].get<int>(), 0);
  EXPECT_TRUE(j["minADE"].is_null());
  EXPECT_TRUE(j["ego"]["MR"].is_null());
}

TEST(FutureWithFullHistory, NeedsTwentyPastStatesAndThirtyFutureOnes) {
  const int64_t step = 100000000;
  std::vector<TimedPosition> series;
  for (int k = -25; k <= 35; ++k) series.push_back({k * step + 3000000, {0.5 * k, 0.0}});
  const auto future = FutureWithFullHistory(series, 0);
  ASSERT_TRUE(future.has_value());
  ASSERT_EQ(future->size(), 30u);
  EXPECT_DOUBLE_EQ((*future)[0].x(), 0.5);
  EXPECT_DOUBLE_EQ((*future)[29].x(), 15.0);
  EXPECT_FALSE(FutureWithFullHistory(series, 6 * step).has_value());   // future ends at 35
  EXPECT_FALSE(FutureWithFullHistory(series, -7 * step).has_value());  // history starts at -25
  std::vector<TimedPosition> gap = series;
  gap.erase(gap.begin() + 20);  // k = -5 missing
  EXPECT_FALSE(FutureWithFullHistory(gap, 0).has_value());
  EXPECT_FALSE(FutureWithFullHistory(gap, 5 * step).has_value());  // history crosses the gap
}

}  // namespace
}  // namespace mapunc::metrics
