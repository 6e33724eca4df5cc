// The lateral error a lane shares along the agent's recent poses: exact against numerical
// integration, the point-mass limit of a sure map, and what it does for a lane the mapper
// is unsure of.
#include "prediction/shared_lane_shift.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mapunc::prediction {
namespace {

constexpr double kDriverB = 0.3;

// The same integral by the trapezoid rule on a fine grid: log evidence and posterior mean.
SharedLaneShift Numerical(const std::vector<double>& o, double bm, double bd) {
  const double lo = -12.0 * (bm + bd) - 5.0, hi = 12.0 * (bm + bd) + 5.0, h = 1e-4;
  double mass = 0.0, first = 0.0;
  for (double x = lo; x <= hi; x += h) {
    double e = -std::abs(x) / bm;
    for (double v : o) e -= std::abs(v - x) / bd;
    mass += std::exp(e) * h;
    first += x * std::exp(e) * h;
  }
  return {std::log(mass / (2.0 * bm)), first / mass};
}

TEST(SharedLaneShift, IsExactAgainstNumericalIntegration) {
  const std::vector<std::vector<double>> cases = {
      {0.0, 0.0, 0.0}, {0.6, 0.5, 0.7}, {-1.2, 0.4, 2.0}, {0.3}, {1.5, 1.5}};
  for (const auto& o : cases)
    for (double bm : {0.05, 0.3, 1.0, 2.5}) {
      const SharedLaneShift exact = EstimateSharedLaneShift(o, bm, kDriverB);
      const SharedLaneShift num = Numerical(o, bm, kDriverB);
      EXPECT_NEAR(exact.log_evidence, num.log_evidence, 1e-4) << "b_map " << bm;
      EXPECT_NEAR(exact.mean_m, num.mean_m, 1e-4) << "b_map " << bm;
    }
}

TEST(SharedLaneShift, ASureMapIsAPointMassAtNoShift) {
  const std::vector<double> o = {0.2, -0.1, 0.4};
  const SharedLaneShift sure = EstimateSharedLaneShift(o, 0.0, kDriverB);
  EXPECT_DOUBLE_EQ(sure.log_evidence, -(0.2 + 0.1 + 0.4) / kDriverB);
  EXPECT_DOUBLE_EQ(sure.mean_m, 0.0);
  // And the limit is continuous: a map sure to a tenth of a millimetre is almost the same.
  const SharedLaneShift nearly = EstimateSharedLaneShift(o, 1e-4, kDriverB);
  EXPECT_NEAR(nearly.log_evidence, sure.log_evidence, 2e-3);
  EXPECT_NEAR(nearly.mean_m, 0.0, 1e-3);
}

TEST(SharedLaneShift, AnUnsureLaneTheAgentDrivesParallelToIsWhereTheAgentSaysAndPaysOnce) {
  // Three poses 0.6 m left of a lane the map places to 1 m: the lane is about 0.6 m further
  // left than mapped, and the vagueness costs what one pose would pay, not three.
  const std::vector<double> o = {0.6, 0.6, 0.6};
  const SharedLaneShift s = EstimateSharedLaneShift(o, 1.0, kDriverB);
  EXPECT_NEAR(s.mean_m, 0.6, 0.15);
  const double b_lat = std::hypot(kDriverB, 1.0);  // each pose on its own
  const double independent = 3.0 * (std::log(kDriverB / b_lat) - 0.6 / b_lat);
  EXPECT_GT(s.log_evidence, independent + 1.0);
}

TEST(SharedLaneShift, OffsetsThatChangeFitWorseThanOffsetsThatStay) {
  // Drifting across the lane over the last second (0, 0.6, 1.2 m) against keeping 0.6 m:
  // the same mean offset, but no single shift explains the drift.
  const SharedLaneShift drift = EstimateSharedLaneShift({0.0, 0.6, 1.2}, 1.0, kDriverB);
  const SharedLaneShift parallel = EstimateSharedLaneShift({0.6, 0.6, 0.6}, 1.0, kDriverB);
  EXPECT_LT(drift.log_evidence, parallel.log_evidence - 2.0);
}

}  // namespace
}  // namespace mapunc::prediction
