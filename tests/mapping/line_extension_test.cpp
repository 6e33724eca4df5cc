#include "mapping/line_extension.hpp"

#include <gtest/gtest.h>

namespace mapunc::mapping {
namespace {

TEST(LineExtension, EvidenceEndsWithinReachAreContinuedToTheEdgeAsExtrapolated) {
  const BevGrid grid = BevGrid::Make(60.0, 30.0, 0.15);
  RawElement e;
  e.cls = MapClass::kBoundary;
  for (double x = -10; x <= 18; x += 0.5)
    e.line.emplace_back(x, 0.5 * 0.1 * x), e.gap_m.push_back(0);
  ExtendEndsToEdge(&e, grid, 15.0);
  // Front: 20 m from x = -30, beyond reach: unchanged. Back: 12 m, continued along its slope.
  EXPECT_EQ(e.start, EndKind::kEvidence);
  EXPECT_NEAR(e.line.front().x(), -10.0, 1e-9);
  EXPECT_EQ(e.end, EndKind::kExtended);
  EXPECT_NEAR(e.line.back().x(), 30.0, 1e-6);
  EXPECT_NEAR(e.line.back().y(), 0.05 * 30.0, 1e-6);
  EXPECT_NEAR(e.extrap_end_m, 12.0 * std::hypot(1.0, 0.05), 1e-6);
  EXPECT_NEAR(e.gap_m.back(), e.extrap_end_m, 1e-6);  // distance to the last evidence
  EXPECT_EQ(e.line.size(), e.gap_m.size());
}

TEST(LineExtension, RangeEdgeEndsAndClosedElementsAreLeftAlone) {
  const BevGrid grid = BevGrid::Make(60.0, 30.0, 0.15);
  RawElement e;
  for (double x = -30; x <= 25; x += 0.5) e.line.emplace_back(x, 2.0), e.gap_m.push_back(0);
  e.start = EndKind::kRangeEdge;
  ExtendEndsToEdge(&e, grid, 60.0);
  EXPECT_NEAR(e.line.front().x(), -30.0, 1e-9);
  EXPECT_NEAR(e.line.back().x(), 30.0, 1e-6);
  RawElement c;
  c.closed = true;
  c.line = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  c.gap_m = {0, 0, 0, 0};
  ExtendEndsToEdge(&c, grid, 60.0);
  EXPECT_EQ(c.line.size(), 4u);
}

}  // namespace
}  // namespace mapunc::mapping

namespace mapunc::mapping {
namespace {

TEST(LineExtension, BoundaryEndsAtTheRangeEdgeMoveToTheGroundTruthsInset) {
  const BevGrid grid = BevGrid::Make(60.0, 30.0, 0.15);
  RawElement e;
  e.cls = MapClass::kBoundary;
  for (double x = -30; x <= 29.7 + 1e-9; x += 0.5)
    e.line.emplace_back(x, -7.0), e.gap_m.push_back(0);
  e.line.back().x() = 29.7;
  e.start = EndKind::kExtended;  // reaches the edge at -30: trimmed to -29.8
  e.end = EndKind::kRangeEdge;   // stops 0.3 m short of it: continued to 29.8
  e.extrap_start_m = 4.0;
  EndAtRangeInset(&e, grid, 0.2);
  EXPECT_NEAR(e.line.front().x(), -29.8, 1e-6);
  EXPECT_NEAR(e.line.back().x(), 29.8, 1e-6);
  EXPECT_NEAR(e.extrap_start_m, 3.8, 1e-6);
  EXPECT_EQ(e.line.size(), e.gap_m.size());
  for (const auto& p : e.line) EXPECT_NEAR(p.y(), -7.0, 1e-9);
  // An end where the evidence stops is not the range edge's: left alone.
  RawElement free = e;
  free.start = free.end = EndKind::kEvidence;
  free.line.front().x() = -30.0;
  EndAtRangeInset(&free, grid, 0.2);
  EXPECT_NEAR(free.line.front().x(), -30.0, 1e-9);
}

}  // namespace
}  // namespace mapunc::mapping
