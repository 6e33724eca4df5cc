#include "common/polyline.hpp"

#include <gtest/gtest.h>

namespace mapunc {
namespace {

TEST(Polyline, AClosedLineCountsItsClosingSegment) {
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(PolylineLength(square, false), 6.0);
  EXPECT_DOUBLE_EQ(PolylineLength(square, true), 8.0);
  EXPECT_DOUBLE_EQ(PolylineLength({{1, 1}}, true), 0.0);
}

TEST(Polyline, DistanceToASegmentIsToItsNearestPointOrEnd) {
  const Eigen::Vector2d a(0, 0), b(4, 0);
  EXPECT_DOUBLE_EQ(PointToSegmentDistance({2, 3}, a, b), 3.0);  // beside it
  EXPECT_DOUBLE_EQ(PointToSegmentDistance({7, 4}, a, b), 5.0);  // past its end
  EXPECT_DOUBLE_EQ(PointToSegmentDistance({3, 4}, a, a), 5.0);  // no length
}

}  // namespace
}  // namespace mapunc
