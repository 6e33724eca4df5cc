#include "mapping/ladder_crossings.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mapunc::mapping {
namespace {

constexpr double kCell = 0.15;

// A piece of marking evidence made of filled rectangles (ego metres), each
// cell centre on the 0.15 m grid counted once, as FindPieces would give it.
struct PieceBuilder {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> boxes;  // lo, hi
  void Box(double x0, double x1, double y0, double y1) { boxes.push_back({{x0, y0}, {x1, y1}}); }
  Piece Build(double rotate_rad = 0.0) const {
    Piece p;
    const Eigen::Rotation2Dd rot(rotate_rad);
    for (int i = -200; i < 200; ++i)
      for (int j = -200; j < 200; ++j) {
        const Eigen::Vector2d c((i + 0.5) * kCell, (j + 0.5) * kCell);
        for (const auto& [lo, hi] : boxes)
          if (c.x() >= lo.x() && c.x() < hi.x() && c.y() >= lo.y() && c.y() < hi.y()) {
            p.pts.push_back(rot * c);
            p.contrast.push_back(100.0f);
            break;
          }
      }
    DescribePiece(&p, kCell);
    return p;
  }
};

// Rails 0.3 m wide at x 10.0-10.3 and 12.7-13.0 across y -6..6, rungs 0.3 m every 1.2 m.
PieceBuilder Ladder() {
  PieceBuilder b;
  b.Box(10.0, 10.3, -6.0, 6.0);
  b.Box(12.7, 13.0, -6.0, 6.0);
  for (double y = -5.7; y < 5.8; y += 1.2) b.Box(10.0, 13.0, y, y + 0.3);
  return b;
}

TEST(LadderCrossings, RailsAndRungsAreALadder) {
  const LadderFit f = FitLadder(Ladder().Build(), kCell, 3, 2.0);
  ASSERT_TRUE(f.found);
  EXPECT_EQ(f.rungs, 10);
  EXPECT_NEAR(f.t_hi - f.t_lo + kCell, 3.0, 0.2);  // rail to rail, outer edges
  EXPECT_NEAR(f.s_hi - f.s_lo + kCell, 12.0, 0.2);
  EXPECT_LT(std::abs(f.along.x()), 0.05);  // the rails run across the road (along y)
}

TEST(LadderCrossings, ALaneLineRunningIntoItOrATurnDoesNotHideIt) {
  PieceBuilder b = Ladder();
  b.Box(13.0, 30.0, 1.6, 1.75);  // a lane line joined to the far rail
  const LadderFit joined = FitLadder(b.Build(), kCell, 3, 2.0);
  ASSERT_TRUE(joined.found);
  EXPECT_EQ(joined.rungs, 10);
  const LadderFit turned = FitLadder(Ladder().Build(0.4), kCell, 3, 2.0);  // on a side road
  ASSERT_TRUE(turned.found);
  EXPECT_GE(turned.rungs, 9);
}

TEST(LadderCrossings, TwoLaneLinesOrABlockOfPaintAreNoLadder) {
  PieceBuilder lanes;  // two solid lines 3 m apart joined by one stop line
  lanes.Box(0.0, 20.0, -1.5, -1.35);
  lanes.Box(0.0, 20.0, 1.35, 1.5);
  lanes.Box(10.0, 10.4, -1.5, 1.5);
  EXPECT_FALSE(FitLadder(lanes.Build(), kCell, 3, 2.0).found);
  PieceBuilder block;  // an arrow's or a bus roof's solid paint
  block.Box(0.0, 3.0, -4.0, 4.0);
  EXPECT_FALSE(FitLadder(block.Build(), kCell, 3, 2.0).found);
  PieceBuilder sparse = Ladder();  // rungs too far apart for a crossing (a lane's width)
  sparse.boxes.resize(2);
  for (double y = -5.7; y < 5.8; y += 3.5) sparse.Box(10.0, 13.0, y, y + 0.3);
  EXPECT_FALSE(FitLadder(sparse.Build(), kCell, 3, 2.0).found);
}

}  // namespace
}  // namespace mapunc::mapping
