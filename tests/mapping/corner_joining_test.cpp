#include "mapping/corner_joining.hpp"

#include <gtest/gtest.h>

namespace mapunc::mapping {
namespace {

RawElement Leg(Eigen::Vector2d a, Eigen::Vector2d b) {
  RawElement e;
  e.cls = MapClass::kBoundary;
  const int n = static_cast<int>((b - a).norm() / 0.5);
  for (int i = 0; i <= n; ++i) e.line.push_back(a + (b - a) * (static_cast<double>(i) / n));
  e.gap_m.assign(e.line.size(), 0.0);
  e.quality = 0.5;
  return e;
}

TEST(CornerJoining, TwoLegsOfAJunctionCornerBecomeOneLineThroughTheCorner) {
  // The kerb along the ego's road (y = 4) up to x = 10.5, the side road's kerb from
  // (12, 5.5) on to y = 15: the outline was cut at the corner (12, 4).
  std::vector<RawElement> lines = {Leg({-20, 4}, {10.5, 4}), Leg({12, 15}, {12, 5.5})};
  lines[1].start = EndKind::kRangeEdge;
  const auto out = JoinCorners(lines);
  ASSERT_EQ(out.size(), 1u);
  const RawElement& l = out[0];
  EXPECT_EQ(l.line.size(), l.gap_m.size());
  bool has_corner = false;
  for (const auto& p : l.line) has_corner |= (p - Eigen::Vector2d(12, 4)).norm() < 1e-9;
  EXPECT_TRUE(has_corner);
  // The free ends stay where they were, with their kinds.
  const bool forward = (l.line.front() - Eigen::Vector2d(-20, 4)).norm() < 1e-9;
  const Eigen::Vector2d other = forward ? l.line.back() : l.line.front();
  EXPECT_NEAR((other - Eigen::Vector2d(12, 15)).norm(), 0.0, 1e-9);
  EXPECT_EQ(forward ? l.end : l.start, EndKind::kRangeEdge);
}

TEST(CornerJoining, CollinearShortOrFarApartLinesAreNotJoined) {
  // Collinear: JoinCollinear's job, not a corner.
  EXPECT_EQ(JoinCorners({Leg({-20, 4}, {0, 4}), Leg({2, 4}, {20, 4})}).size(), 2u);
  // A parked car's outline: legs of 2 m.
  EXPECT_EQ(JoinCorners({Leg({-20, 4}, {0, 4}), Leg({1, 3}, {1, 1})}).size(), 2u);
  // The corner 8 m beyond one leg's end.
  EXPECT_EQ(JoinCorners({Leg({-20, 4}, {4, 4}), Leg({12, 15}, {12, 5})}).size(), 2u);
  // An end that was continued to the range edge is no free end.
  std::vector<RawElement> lines = {Leg({-20, 4}, {10.5, 4}), Leg({12, 15}, {12, 5.5})};
  lines[0].end = EndKind::kExtended;
  EXPECT_EQ(JoinCorners(lines).size(), 2u);
}

}  // namespace
}  // namespace mapunc::mapping
