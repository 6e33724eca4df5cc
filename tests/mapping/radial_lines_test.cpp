#include "mapping/radial_lines.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mapunc::mapping {
namespace {

std::vector<Eigen::Vector2d> Segment(Eigen::Vector2d a, Eigen::Vector2d b) {
  std::vector<Eigen::Vector2d> l;
  for (int i = 0; i <= 20; ++i) l.push_back(a + (b - a) * (i / 20.0));
  return l;
}

TEST(RadialLines, ASmearEdgePointingAtTheRigIsFound) {
  // From a side camera out at 40 degrees, 5 to 12 m away: its line runs through the rig.
  const Eigen::Vector2d dir(std::cos(0.7), std::sin(0.7));
  EXPECT_TRUE(
      PointsAtRig(Segment(Eigen::Vector2d(1, 0) + 5 * dir, Eigen::Vector2d(1, 0) + 12 * dir), 1.5));
  // The same edge seen from behind the rear axle (x = -1) still passes within 1.5 m.
  EXPECT_TRUE(PointsAtRig(
      Segment(Eigen::Vector2d(-1, 0) + 5 * dir, Eigen::Vector2d(-1, 0) + 12 * dir), 1.5));
}

TEST(RadialLines, AKerbBesideTheEgoIsNot) {
  // Parallel to the heading 3.5 m to the side.
  EXPECT_FALSE(PointsAtRig(Segment({-20, 3.5}, {20, 3.5}), 1.5));
  // A cross road's kerb ahead, perpendicular to the heading, 12 m in front.
  EXPECT_FALSE(PointsAtRig(Segment({12, -10}, {12, 10}), 1.5));
  // A curved line is no viewing ray even if its chord would point at the rig.
  std::vector<Eigen::Vector2d> arc;
  for (int i = 0; i <= 30; ++i) {
    const double a = 0.05 * i;
    arc.emplace_back(5 + 10 * std::sin(a), 10 * (1 - std::cos(a)));
  }
  EXPECT_FALSE(PointsAtRig(arc, 1.5));
}

TEST(RadialLines, AngleToHeadingIsFoldedIntoAQuarterTurn) {
  EXPECT_NEAR(AngleToHeading(Segment({0, 0}, {10, 0})), 0.0, 1e-9);
  EXPECT_NEAR(AngleToHeading(Segment({10, 0}, {0, 0})), 0.0, 1e-9);
  EXPECT_NEAR(AngleToHeading(Segment({0, 0}, {0, -10})), M_PI / 2, 1e-9);
  EXPECT_NEAR(AngleToHeading(Segment({0, 0}, {-10, 10})), M_PI / 4, 1e-9);
}

}  // namespace
}  // namespace mapunc::mapping
