#include "mapping/crossing_cuts.hpp"

#include <gtest/gtest.h>

namespace mapunc::mapping {
namespace {

RawElement Straight(Eigen::Vector2d a, Eigen::Vector2d b, MapClass cls) {
  RawElement e;
  e.cls = cls;
  for (int i = 0; i <= 100; ++i) e.line.push_back(a + (b - a) * (i / 100.0));
  e.gap_m.assign(e.line.size(), 0.0);
  return e;
}

RawElement Crossing(double x0, double x1, double y0, double y1) {
  RawElement c;
  c.cls = MapClass::kPedCrossing;
  c.closed = true;
  c.line = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  c.gap_m.assign(4, 0.0);
  return c;
}

TEST(CrossingCuts, ADividerThroughAZebraBecomesTwoEndingAtIt) {
  // A zebra across the road at x = 10..13, the divider along the road through it.
  const auto out = CutAtCrossings({Straight({-30, 1.75}, {30, 1.75}, MapClass::kDivider)},
                                  {Crossing(10, 13, -7, 7)}, 0.3, 3.0);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].line.back().x(), 9.7, 0.7);
  EXPECT_EQ(out[0].end, EndKind::kVisible);
  EXPECT_NEAR(out[1].line.front().x(), 13.3, 0.7);
  EXPECT_EQ(out[1].start, EndKind::kVisible);
  for (const auto& piece : out)
    for (const auto& p : piece.line) EXPECT_FALSE(p.x() > 9.7 && p.x() < 13.3) << p.x();
}

TEST(CrossingCuts, AlongOnlyCutsAKerbAlongAZebraButNotOneBesideItsEnd) {
  const RawElement kerb = Straight({-30, -7}, {30, -7}, MapClass::kBoundary);
  // A zebra across the ego's road (long axis across it) ends at the kerb: kept whole.
  EXPECT_EQ(CutAtCrossings({kerb}, {Crossing(10, 13, -7.1, 7.1)}, 1.0, 0.0, true).size(), 1u);
  // A side road's zebra in its mouth (long axis along the ego's road), the kerb line
  // joined across the mouth runs along it: cut there.
  const auto out = CutAtCrossings({kerb}, {Crossing(5, 15, -10, -7.2)}, 1.0, 0.0, true);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_LT(out[0].line.back().x(), 5.0);
  EXPECT_GT(out[1].line.front().x(), 15.0);
}

}  // namespace
}  // namespace mapunc::mapping

namespace mapunc::mapping {
namespace {

TEST(CrossingCuts, ACrossingIsGrownToTheKerbsWithinReachOnly) {
  // Stripes found from y = -2 to 3 of a road with kerbs at y = -7 and 7.
  std::vector<RawElement> crossings = {Crossing(10, 13, -2, 3)};
  const std::vector<RawElement> kerbs = {Straight({-30, -7}, {30, -7}, MapClass::kBoundary),
                                         Straight({-30, 7}, {30, 7}, MapClass::kBoundary)};
  GrowCrossingsToBoundaries(&crossings, kerbs, 15.0);
  double miny = 1e9, maxy = -1e9, minx = 1e9, maxx = -1e9;
  for (const auto& p : crossings[0].line) {
    miny = std::min(miny, p.y()), maxy = std::max(maxy, p.y());
    minx = std::min(minx, p.x()), maxx = std::max(maxx, p.x());
  }
  EXPECT_NEAR(miny, -7.0, 1e-6);
  EXPECT_NEAR(maxy, 7.0, 1e-6);
  EXPECT_NEAR(minx, 10.0, 1e-6);  // its depth along the road is kept
  EXPECT_NEAR(maxx, 13.0, 1e-6);
  EXPECT_NEAR(crossings[0].grown_m, 5.0 + 4.0, 1e-6);  // for the b model
  EXPECT_EQ(crossings[0].open_ends, 0);
  // A kerb farther than the reach leaves that end alone, and open.
  std::vector<RawElement> far = {Crossing(10, 13, -2, 3)};
  GrowCrossingsToBoundaries(&far, kerbs, 4.5);
  double far_miny = 1e9, far_maxy = -1e9;
  for (const auto& p : far[0].line)
    far_miny = std::min(far_miny, p.y()), far_maxy = std::max(far_maxy, p.y());
  EXPECT_NEAR(far_miny, -2.0, 1e-6);
  EXPECT_NEAR(far_maxy, 7.0, 1e-6);
  EXPECT_NEAR(far[0].grown_m, 4.0, 1e-6);
  EXPECT_EQ(far[0].open_ends, 1);
}

}  // namespace
}  // namespace mapunc::mapping

namespace mapunc::mapping {
namespace {

const BevGrid kGrid = BevGrid::Make(60.0, 30.0, 0.15);

// The ego's right kerb at y = -6 stops at x = 8, 1 m before a side road's zebra
// (x = 9..17, y = -6.2..-9.2) in the side road's mouth.
RawElement KerbToMouth() {
  RawElement kerb = Straight({-30, -6}, {8, -6}, MapClass::kBoundary);
  kerb.start = EndKind::kRangeEdge;
  return kerb;
}

TEST(SideRoadKerbs, AKerbStoppingAtASideRoadsZebraTurnsIntoTheSideRoad) {
  std::vector<RawElement> b = {KerbToMouth()};
  TurnKerbsIntoSideRoads(&b, {Crossing(9, 17, -9.2, -6.2)}, kGrid, 4.0);
  ASSERT_EQ(b.size(), 1u);
  const RawElement& k = b[0];
  ASSERT_EQ(k.line.size(), k.gap_m.size());
  // On to the zebra's near end, then away from the ego's road to the range edge.
  EXPECT_NEAR(k.line.back().x(), 9.0, 1e-9);
  EXPECT_NEAR(k.line.back().y(), -15.0, 1e-9);
  EXPECT_EQ(k.end, EndKind::kExtended);
  EXPECT_EQ(k.start, EndKind::kRangeEdge);
  EXPECT_NEAR(k.extrap_end_m, 1.0 + 9.0, 1e-9);
  // The added part is unseen: its gap grows along it.
  EXPECT_NEAR(k.gap_m.back(), 10.0, 1e-9);
  for (size_t i = 1; i < k.line.size(); ++i) {
    if (k.line[i].x() > 8.0 + 1e-9) {
      EXPECT_GT(k.gap_m[i], k.gap_m[i - 1]);
    }
  }
  // Nothing of the old line moved.
  EXPECT_NEAR(k.line[100].x(), 8.0, 1e-9);
}

TEST(SideRoadKerbs, TheStartOfALineTurnsToo) {
  // The kerb beyond the mouth, drawn from the mouth away: its start turns at x = 17.
  RawElement kerb = Straight({18, -6}, {30, -6}, MapClass::kBoundary);
  kerb.end = EndKind::kRangeEdge;
  std::vector<RawElement> b = {kerb};
  TurnKerbsIntoSideRoads(&b, {Crossing(9, 17, -9.2, -6.2)}, kGrid, 4.0);
  EXPECT_EQ(b[0].start, EndKind::kExtended);
  EXPECT_NEAR(b[0].line.front().x(), 17.0, 1e-9);
  EXPECT_NEAR(b[0].line.front().y(), -15.0, 1e-9);
  EXPECT_NEAR(b[0].line.back().x(), 30.0, 1e-9);
}

TEST(SideRoadKerbs, OnlyFreeKerbEndsAlongAZebraInTheMouthTurn) {
  const RawElement zebra = Crossing(9, 17, -9.2, -6.2);
  auto unchanged = [&](RawElement kerb, const RawElement& crossing) {
    std::vector<RawElement> b = {kerb};
    TurnKerbsIntoSideRoads(&b, {crossing}, kGrid, 4.0);
    return b[0].line.size() == kerb.line.size() && b[0].end == kerb.end;
  };
  EXPECT_FALSE(unchanged(KerbToMouth(), zebra));  // the case above
  // The end was continued to the range edge already, or is where the paint visibly stops.
  RawElement extended = KerbToMouth();
  extended.end = EndKind::kExtended;
  EXPECT_TRUE(unchanged(extended, zebra));
  // Stops too far before the zebra.
  EXPECT_TRUE(unchanged(Straight({-30, -6}, {2, -6}, MapClass::kBoundary), zebra));
  // A zebra across the ego's road (its long axis across the kerb).
  EXPECT_TRUE(unchanged(KerbToMouth(), Crossing(9, 12, -6, 6)));
  // A zebra on the ego's side of the kerb is not in a side road's mouth.
  EXPECT_TRUE(unchanged(KerbToMouth(), Crossing(9, 17, -5.8, -2.8)));
  // Too short a line to know its direction.
  EXPECT_TRUE(unchanged(Straight({5, -6}, {8, -6}, MapClass::kBoundary), zebra));
}

}  // namespace
}  // namespace mapunc::mapping

namespace mapunc::mapping {
namespace {

TEST(CrossingCuts, DividersStoppingShortOfAZebraAreContinuedToItsEdge) {
  // The ego's road along x: a zebra across it at x = 10..13. One divider's
  // paint stops 4 m before it, one 9 m before (beyond reach), one was cut at it.
  std::vector<RawElement> dividers = {Straight({-30, 1.75}, {6, 1.75}, MapClass::kDivider),
                                      Straight({-30, -1.75}, {1, -1.75}, MapClass::kDivider),
                                      Straight({13.3, 1.75}, {30, 1.75}, MapClass::kDivider)};
  dividers[0].end = EndKind::kEvidence;
  dividers[1].end = EndKind::kVisible;
  dividers[2].start = EndKind::kAtCrossing;
  dividers[2].end = EndKind::kRangeEdge;
  ZebraEndOptions o;
  o.max_gap_m = 7.0;
  o.margin_m = 0.0;
  ContinueDividersToCrossings(&dividers, {Crossing(10, 13, -7, 7)}, o);
  EXPECT_NEAR(dividers[0].line.back().x(), 10.0, 1e-6);
  EXPECT_NEAR(dividers[0].line.back().y(), 1.75, 1e-6);
  EXPECT_EQ(dividers[0].end, EndKind::kAtCrossing);
  EXPECT_NEAR(dividers[0].extrap_end_m, 4.0, 1e-6);  // no evidence there
  EXPECT_NEAR(dividers[0].gap_m.back(), 4.0, 1e-6);
  EXPECT_EQ(dividers[0].line.size(), dividers[0].gap_m.size());
  EXPECT_NEAR(dividers[1].line.back().x(), 1.0, 1e-9);
  EXPECT_EQ(dividers[1].end, EndKind::kVisible);
  EXPECT_NEAR(dividers[2].line.front().x(), 13.0, 1e-6);  // the margin given back
  EXPECT_EQ(dividers[2].end, EndKind::kRangeEdge);
}

TEST(CrossingCuts, ASideRoadsDividerRunsOnUnderItsZebraToTheJunction) {
  // A side road leaving the ego's road to the left (along +y); its zebra lies
  // in its mouth at y = 7.25..10.25, the junction a kerb stone's width before it.
  std::vector<RawElement> dividers = {Straight({20, 15}, {20, 12}, MapClass::kDivider)};
  dividers[0].end = EndKind::kEvidence;
  ZebraEndOptions o;
  ContinueDividersToCrossings(&dividers, {Crossing(15, 25, 7.25, 10.25)}, o);
  EXPECT_NEAR(dividers[0].line.back().y(), 7.25 - o.side_road_past_m, 1e-6);
  EXPECT_EQ(dividers[0].end, EndKind::kAtCrossing);
  // A zebra beside the line's end, not ahead of it, changes nothing.
  std::vector<RawElement> beside = {Straight({20, 15}, {20, 12}, MapClass::kDivider)};
  beside[0].end = EndKind::kEvidence;
  ContinueDividersToCrossings(&beside, {Crossing(25, 35, 7.25, 10.25)}, o);
  EXPECT_NEAR(beside[0].line.back().y(), 12.0, 1e-9);
  EXPECT_EQ(beside[0].end, EndKind::kEvidence);
}

}  // namespace
}  // namespace mapunc::mapping
