#include "mapping/curvature_breaks.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mapunc::mapping {
namespace {

// Straight along +x from x0 for `straight_m`, then an arc of radius r (left),
// sampled every 0.5 m with a little lateral wobble (evidence noise).
RawElement StraightThenArc(double x0, double straight_m, double arc_m, double r) {
  RawElement e;
  int i = 0;
  for (double s = 0; s <= straight_m + arc_m + 1e-9; s += 0.5, ++i) {
    Eigen::Vector2d p;
    if (s <= straight_m) {
      p = {x0 + s, 2.0};
    } else {
      const double a = (s - straight_m) / r;
      p = {x0 + straight_m + r * std::sin(a), 2.0 + r * (1.0 - std::cos(a))};
    }
    p.y() += 0.03 * ((i % 3) - 1);
    e.line.push_back(p);
    e.gap_m.push_back(0.0);
  }
  return e;
}

TEST(CurvatureBreaks, StraightIntoABendIsCutWhereTheBendStarts) {
  const RawElement e = StraightThenArc(-25.0, 22.0, 25.0, 60.0);
  const auto br = FindCurvatureBreaks(e);
  ASSERT_EQ(br.size(), 1u);
  EXPECT_NEAR(br[0].point.x(), -3.0, 3.0);
  EXPECT_NEAR(br[0].point.y(), 2.0, 0.3);
  EXPECT_GT(br[0].tangent.x(), 0.99);
}

TEST(CurvatureBreaks, OneStraightOrOneBendHasNoBreak) {
  EXPECT_TRUE(FindCurvatureBreaks(StraightThenArc(-25.0, 50.0, 0.0, 60.0)).empty());
  EXPECT_TRUE(FindCurvatureBreaks(StraightThenArc(-25.0, 0.0, 45.0, 60.0)).empty());
}

TEST(CurvatureBreaks, TheStraightContinuationOfAnExtrapolatedEndIsNoBreak) {
  // An arc whose last 15 m were continued straight (no evidence there).
  RawElement e = StraightThenArc(-25.0, 0.0, 30.0, 60.0);
  const Eigen::Vector2d tip = e.line.back(),
                        d = (e.line.back() - e.line[e.line.size() - 2]).normalized();
  for (double s = 0.5; s <= 15.0; s += 0.5) e.line.push_back(tip + s * d), e.gap_m.push_back(s);
  e.extrap_end_m = 15.0;
  EXPECT_TRUE(FindCurvatureBreaks(e).empty());
}

}  // namespace
}  // namespace mapunc::mapping
