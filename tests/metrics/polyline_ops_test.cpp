#include "metrics/polyline_ops.hpp"

#include <gtest/gtest.h>

namespace mapunc::metrics {
namespace {

TEST(PolylineOps, ResamplesOpenLineEvenlyIncludingEnds) {
  const Points2 line{{0, 0}, {3, 0}, {3, 4}};  // length 7
  const Points2 out = ResampleEvenly(line, 8, false);
  ASSERT_EQ(out.size(), 8u);
  EXPECT_NEAR(out[0].x(), 0, 1e-12);
  EXPECT_NEAR(out[3].x(), 3, 1e-12);  // s = 3: the corner
  EXPECT_NEAR(out[3].y(), 0, 1e-12);
  EXPECT_NEAR(out[5].y(), 2, 1e-12);  // s = 5
  EXPECT_NEAR(out[7].y(), 4, 1e-12);
}

TEST(PolylineOps, ClosedRingIsWalkedOnceAndEndsAtItsStart) {
  const Points2 square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(PolylineLength(square, true), 8.0);
  EXPECT_DOUBLE_EQ(PolylineLength(square, false), 6.0);
  const Points2 out = ResampleEvenly(square, 9, true);  // spacing 1
  EXPECT_NEAR((out[2] - Eigen::Vector2d(2, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((out[7] - Eigen::Vector2d(0, 1)).norm(), 0, 1e-12);
  EXPECT_NEAR((out[8] - out[0]).norm(), 0, 1e-12);
}

TEST(PolylineOps, ArcLengthHelpersWrapOnRings) {
  const Points2 square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_NEAR((PointAtArcLength(square, true, -1.0) - Eigen::Vector2d(0, 1)).norm(), 0, 1e-12);
  EXPECT_NEAR((PointAtArcLength(square, true, 9.0) - Eigen::Vector2d(1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(ArcLengthOfNearest(square, true, {2.5, 1.0}), 3.0, 1e-12);
  EXPECT_NEAR(ArcLengthOfNearest(square, true, {-0.5, 0.5}), 7.5, 1e-12);
}

TEST(PolylineOps, DistanceBetweenPolylines) {
  const Points2 a{{0, 0}, {10, 0}};
  EXPECT_NEAR(PolylineDistance(a, {{5, 3}, {5, 8}}), 3.0, 1e-12);
  EXPECT_NEAR(PolylineDistance(a, {{5, -1}, {5, 1}}), 0.0, 1e-12);   // crossing
  EXPECT_NEAR(PolylineDistance(a, {{13, 4}, {20, 4}}), 5.0, 1e-12);  // corner to corner
  EXPECT_TRUE(PolylinesWithin(a, {{5, 3.9}, {5, 8}}, 4.0));
  EXPECT_FALSE(PolylinesWithin(a, {{5, 4.1}, {5, 8}}, 4.0));
}

}  // namespace
}  // namespace mapunc::metrics
