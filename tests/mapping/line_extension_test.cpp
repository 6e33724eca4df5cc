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
