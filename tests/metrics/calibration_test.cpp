#include "metrics/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mapunc::metrics {
namespace {

// Laplace(0, b) by inverse CDF from a seeded generator.
double SampleLaplace(std::mt19937_64& rng, double b) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  double x = u(rng);
  while (x == -0.5) x = u(rng);
  return -b * (x < 0 ? -1.0 : 1.0) * std::log(1.0 - 2.0 * std::abs(x));
}

// Draws n coordinates per axis from a true Laplace with scale `true_b` and scores them with the
// claimed scale `claimed_b`.
LaplaceCalibration Simulate(int n, double true_b, double claimed_b, uint64_t seed) {
  std::mt19937_64 rng(seed);
  LaplaceCalibration cal;
  for (int i = 0; i < n; ++i) {
    const double mu_x = 0.01 * i, mu_y = -0.02 * i;
    cal.Add(0, mu_x + SampleLaplace(rng, true_b), mu_x, claimed_b);
    cal.Add(1, mu_y + SampleLaplace(rng, true_b), mu_y, claimed_b);
  }
  return cal;
}

TEST(LaplaceCalibration, TrueScaleCoversHalfAndNinetyPercent) {
  const int n = 20000;
  const double b = 0.3;
  const LaplaceCalibration cal = Simulate(n, b, b, 42);
  for (int axis = 0; axis < 2; ++axis) {
    const CalibrationSummary s = cal.Axis(axis);
    EXPECT_EQ(s.count, n);
    // Four binomial standard errors.
    EXPECT_NEAR(s.coverage_50, 0.5, 4.0 * std::sqrt(0.25 / n));
    EXPECT_NEAR(s.coverage_90, 0.9, 4.0 * std::sqrt(0.09 / n));
    // z ~ Exp(1) has unit variance: NLL = log 2b + mean z.
    EXPECT_NEAR(s.nll, 1.0 + std::log(2.0 * b), 4.0 / std::sqrt(n));
    EXPECT_NEAR(s.mean_z, 1.0, 4.0 / std::sqrt(n));
  }
  const CalibrationSummary all = cal.Overall();
  EXPECT_EQ(all.count, 2 * n);
  EXPECT_NEAR(all.coverage_90, 0.9, 4.0 * std::sqrt(0.09 / (2 * n)));
}

TEST(LaplaceCalibration, MisScaledBGivesUnderAndOverCoverage) {
  const int n = 20000;
  // Claiming b/2 when the truth has b: P(|e| <= (b/2) ln 2) = 1 - 2^-0.5.
  const CalibrationSummary over_confident = Simulate(n, 0.4, 0.2, 7).Overall();
  EXPECT_NEAR(over_confident.coverage_50, 1.0 - std::pow(2.0, -0.5), 0.015);
  EXPECT_NEAR(over_confident.coverage_90, 1.0 - std::pow(10.0, -0.5), 0.015);
  EXPECT_LT(over_confident.coverage_90, 0.8);
  // Claiming 2b: P(|e| <= 2b ln 2) = 1 - 2^-2 = 0.75 and 1 - 10^-2 = 0.99.
  const CalibrationSummary under_confident = Simulate(n, 0.4, 0.8, 8).Overall();
  EXPECT_NEAR(under_confident.coverage_50, 0.75, 0.015);
  EXPECT_NEAR(under_confident.coverage_90, 0.99, 0.005);
  // Both mis-scalings cost likelihood against the true scale.
  const CalibrationSummary right = Simulate(n, 0.4, 0.4, 9).Overall();
  EXPECT_LT(right.nll, over_confident.nll);
  EXPECT_LT(right.nll, under_confident.nll);
}

TEST(LaplaceCalibration, InvalidScalesAreCountedNotScored) {
  LaplaceCalibration cal;
  cal.Add(0, 1.0, 1.0, 0.0);
  cal.Add(0, 1.0, 1.0, std::nan(""));
  cal.Add(0, 1.0, 1.2, 0.5);
  EXPECT_EQ(cal.Axis(0).count, 1);
  EXPECT_EQ(cal.Axis(0).invalid_scale, 2);
  EXPECT_TRUE(std::isnan(cal.Axis(1).coverage_50));
}

TEST(CorrespondingGroundTruth, OpenLineFollowsThePredictedDirection) {
  const Points2 gt{{0, 0}, {19, 0}};
  Points2 pred;
  for (int k = 0; k < 20; ++k) pred.emplace_back(19.0 - k + 0.1, 0.2);  // reversed, offset
  const Points2 truth = CorrespondingGroundTruth(pred, false, gt);
  ASSERT_EQ(truth.size(), 20u);
  for (int k = 0; k < 20; ++k) {
    EXPECT_NEAR(truth[k].x(), 19.0 - k, 1e-9);
    EXPECT_NEAR(truth[k].y(), 0.0, 1e-9);
  }
}

TEST(CorrespondingGroundTruth, ClosedPolygonFindsStartAndDirection) {
  // A 4 m x 6 m crossing (perimeter 20 m), predicted with 20 vertices starting 2.3 m into the
  // ring, walking backwards.
  const Points2 ring{{0, 0}, {4, 0}, {4, 6}, {0, 6}};
  Points2 pred;
  for (int k = 0; k < 20; ++k) pred.push_back(PointAtArcLength(ring, true, 2.3 - k * 1.0));
  const Points2 truth = CorrespondingGroundTruth(pred, true, ring);
  ASSERT_EQ(truth.size(), 20u);
  for (int k = 0; k < 20; ++k) EXPECT_NEAR((truth[k] - pred[k]).norm(), 0.0, 1e-9) << k;
}

TEST(CorrespondingGroundTruth, NoisyClosedPolygonStillAlignsVertexByVertex) {
  const Points2 ring{{0, 0}, {4, 0}, {4, 6}, {0, 6}};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.1);
  Points2 exact, pred;
  for (int k = 0; k < 20; ++k) {
    exact.push_back(PointAtArcLength(ring, true, 7.6 + k * 1.0));
    pred.push_back(exact.back() + Eigen::Vector2d(noise(rng), noise(rng)));
  }
  const Points2 truth = CorrespondingGroundTruth(pred, true, ring);
  for (int k = 0; k < 20; ++k) EXPECT_LT((truth[k] - exact[k]).norm(), 0.35) << k;
}

}  // namespace
}  // namespace mapunc::metrics
