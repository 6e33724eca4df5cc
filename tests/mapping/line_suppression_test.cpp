#include "mapping/line_suppression.hpp"

#include <gtest/gtest.h>

namespace mapunc::mapping {
namespace {

RawElement Line(MapClass cls, double x0, double x1, double y, double quality) {
  RawElement e;
  e.cls = cls;
  e.quality = quality;
  for (double x = x0; x <= x1 + 1e-9; x += 0.5) e.line.emplace_back(x, y), e.gap_m.push_back(0);
  return e;
}

TEST(LineSuppression, ACopyAlongABetterLineIsDroppedNeighboursAndOtherClassesStay) {
  std::vector<RawElement> lines = {
      Line(MapClass::kBoundary, -30, 30, 7.0, 0.6),   // the kerb, 45 of its 60 m found again below
      Line(MapClass::kBoundary, -20, 25, 7.4, 0.9),   // the same kerb, better supported
      Line(MapClass::kBoundary, -30, 30, 3.5, 0.5),   // another line 3.5 m away
      Line(MapClass::kBoundary, -30, -14, 7.2, 0.3),  // mostly where the better copy is not
      Line(MapClass::kDivider, -30, 30, 7.1, 0.95)};  // other class: not compared
  const auto out = SuppressDuplicateLines(lines, MapClass::kBoundary, 1.0, 0.5);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_DOUBLE_EQ(out[0].line.front().y(), 7.4);
  EXPECT_DOUBLE_EQ(out[1].line.front().y(), 3.5);
  EXPECT_DOUBLE_EQ(out[2].line.front().y(), 7.2);
  EXPECT_EQ(out[3].cls, MapClass::kDivider);
}

}  // namespace
}  // namespace mapunc::mapping
