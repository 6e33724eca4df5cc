#include "mapping/kerb_lines.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {
namespace {

// Background (markings removed): asphalt 60 for |y| < 7 m, sidewalk 150 beyond.
struct Road {
  BevGrid grid = BevGrid::Make(60.0, 30.0, 0.15);
  cv::Mat background, observed;
  Road() {
    background = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(60));
    observed = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(255));
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c)
        if (std::abs(grid.CellCentre(r, c).y()) > 7.0) background.at<uint8_t>(r, c) = 150;
  }
};

RawElement LineAt(double y) {
  RawElement e;
  for (double x = -20; x <= 20; x += 0.5) e.line.emplace_back(x, y), e.gap_m.push_back(0.0);
  return e;
}

TEST(KerbLines, SidesOfADividerAreRoadAndOfAKerbOnlyOne) {
  Road r;
  const LineSides divider =
      ClassifySides(LineAt(1.75).line, r.background, r.observed, 60, 25, r.grid);
  EXPECT_LT(divider.off_left, 0.05);
  EXPECT_LT(divider.off_right, 0.05);
  // Kerb stone at y = 7.1 (just outside the asphalt): sidewalk to its left.
  const LineSides kerb = ClassifySides(LineAt(7.1).line, r.background, r.observed, 60, 25, r.grid);
  EXPECT_GT(kerb.off_left, 0.95);
  EXPECT_LT(kerb.off_right, 0.05);
}

TEST(KerbLines, KerbsBecomeBoundariesShiftedTowardsTheRoad) {
  Road r;
  std::vector<RawElement> lines = {LineAt(1.75), LineAt(7.1), LineAt(-7.1)};
  const std::vector<RawElement> kerbs =
      TakeKerbs(&lines, r.background, r.observed, 60, 25, r.grid, 0.12);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NEAR(lines[0].line.front().y(), 1.75, 1e-9);
  ASSERT_EQ(kerbs.size(), 2u);
  for (const auto& k : kerbs) {
    EXPECT_EQ(k.cls, MapClass::kBoundary);
    const double y = k.line[k.line.size() / 2].y();
    EXPECT_NEAR(std::abs(y), 7.1 - 0.12, 1e-6);  // moved towards the ego's road
  }
}

TEST(KerbLines, RegionOutlineAlongAKerbIsTrimmedElsewhereKept) {
  RawElement kerb = LineAt(7.0);  // x in [-20, 20]
  RawElement region;
  for (double x = -29; x <= 29; x += 0.5)
    region.line.emplace_back(x, 7.3), region.gap_m.push_back(0);
  region.start = region.end = EndKind::kRangeEdge;
  const auto parts = TrimAlongKerbs({region}, {kerb}, 1.0, 4.0);
  ASSERT_EQ(parts.size(), 2u);  // x < -21 and x > 21 remain (each ~8 m)
  for (const auto& p : parts) {
    for (const auto& q : p.line) EXPECT_GT(std::abs(q.x()), 20.0);
    const bool low = p.line.front().x() < 0;
    EXPECT_EQ(low ? p.start : p.end, EndKind::kRangeEdge);  // the untouched end keeps its kind
    EXPECT_EQ(low ? p.end : p.start, EndKind::kEvidence);
  }
}

}  // namespace
}  // namespace mapunc::mapping
