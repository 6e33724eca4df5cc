#include "mapping/element_extraction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "tests/support/shipped_config.hpp"

namespace mapunc::mapping {
namespace {

using mapunc::testing::ShippedMapperOptions;

// A BEV patch drawn directly in grid cells: asphalt 60, sidewalks 150 beyond
// |y| = 7 m, and whatever the test paints.
struct Patch {
  BevGrid grid = BevGrid::Make(60.0, 30.0, 0.15);
  BevImage bev;
  Patch() {
    bev.gray = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(60));
    bev.observed = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(255));
    bev.camera = cv::Mat(grid.rows, grid.cols, CV_8SC1, cv::Scalar(0));
    bev.observed_fraction = 1.0;
    FillRect({30.0, 15.0}, {-30.0, 7.0}, 150);
    FillRect({30.0, -7.0}, {-30.0, -15.0}, 150);
  }
  cv::Point2f Px(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d g = grid.ToGrid(p);
    return {static_cast<float>(g.y()), static_cast<float>(g.x())};  // (col, row)
  }
  void FillRect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int gray) {
    cv::rectangle(bev.gray, Px(a), Px(b), cv::Scalar(gray), cv::FILLED);
  }
  // A painted line of width ~w between two ground points.
  void Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double w, int gray) {
    const Eigen::Vector2d d = (b - a).normalized(), n(-d.y(), d.x());
    std::vector<cv::Point> poly;
    const std::vector<Eigen::Vector2d> corners = {a + n * w / 2, b + n * w / 2, b - n * w / 2,
                                                  a - n * w / 2};
    for (const Eigen::Vector2d& p : corners) {
      const cv::Point2f q = Px(p);
      poly.emplace_back(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
    }
    cv::fillPoly(bev.gray, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(gray));
  }
};

double MeanAbsY(const RawElement& e, double y) {
  double s = 0;
  for (const auto& p : e.line) s += std::abs(p.y() - y);
  return s / e.line.size();
}

TEST(ElementExtraction, SolidAndDashedDividersBecomeOneLineEach) {
  Patch p;
  p.Line({-30, 1.75}, {30, 1.75}, 0.15, 220);                                          // solid
  for (double x = -30; x < 30; x += 6) p.Line({x, -1.75}, {x + 3, -1.75}, 0.15, 220);  // dashed
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  int dividers = 0;
  for (const auto& e : els) {
    if (e.cls != MapClass::kDivider) continue;
    ++dividers;
    const double y = e.line.front().y() > 0 ? 1.75 : -1.75;
    EXPECT_LT(MeanAbsY(e, y), 0.08);
    EXPECT_GT(PolylineLength(e.line, false), 55.0);  // dashes joined over the whole range
    EXPECT_LT(e.spread_m, 0.1);
  }
  EXPECT_EQ(dividers, 2);
}

TEST(ElementExtraction, BoundariesFollowTheKerbs) {
  Patch p;
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  int left = 0, right = 0;
  for (const auto& e : els) {
    if (e.cls != MapClass::kBoundary) continue;
    if (MeanAbsY(e, 7.0) < 0.25) ++left;
    if (MeanAbsY(e, -7.0) < 0.25) ++right;
    // The range edge ends them (as the ground truth is clipped).
    EXPECT_EQ(e.start, EndKind::kRangeEdge);
    EXPECT_EQ(e.end, EndKind::kRangeEdge);
  }
  EXPECT_EQ(left, 1);
  EXPECT_EQ(right, 1);
}

TEST(ElementExtraction, ZebraStripesBecomeOneClosedPolygon) {
  Patch p;
  for (double y = -6.5; y <= 6.5; y += 1.0) p.Line({9.0, y}, {12.0, y}, 0.5, 225);
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  int crossings = 0;
  for (const auto& e : els) {
    if (e.cls == MapClass::kDivider) ADD_FAILURE() << "stripe taken for a divider";
    if (e.cls != MapClass::kPedCrossing) continue;
    ++crossings;
    EXPECT_TRUE(e.closed);
    ASSERT_EQ(e.line.size(), 4u);
    double minx = 1e9, maxx = -1e9, miny = 1e9, maxy = -1e9;
    for (const auto& q : e.line) {
      minx = std::min(minx, q.x()), maxx = std::max(maxx, q.x());
      miny = std::min(miny, q.y()), maxy = std::max(maxy, q.y());
    }
    EXPECT_NEAR(minx, 9.0, 0.2);
    EXPECT_NEAR(maxx, 12.0, 0.2);
    // Stripes span y = -6.75..6.75; the crossing reaches the kerbs at +-7 (a zebra
    // spans the road).
    EXPECT_NEAR(miny, -7.0, 0.25);
    EXPECT_NEAR(maxy, 7.0, 0.25);
  }
  EXPECT_EQ(crossings, 1);
}

TEST(ElementExtraction, ZebraWithStripesHiddenInTheMiddleStaysOnePolygon) {
  Patch p;
  // Stripes at y = -6.5..-1.5 and 3.5..6.5: 4 m (four stripes) hidden by a car between them.
  for (double y = -6.5; y <= 6.5; y += 1.0)
    if (y < -1.0 || y > 3.0) p.Line({9.0, y}, {12.0, y}, 0.5, 225);
  // A second zebra far along the road is another crossing.
  for (double y = -6.5; y <= 6.5; y += 1.0) p.Line({-22.0, y}, {-19.0, y}, 0.5, 225);
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  std::vector<const RawElement*> crossings;
  for (const auto& e : els)
    if (e.cls == MapClass::kPedCrossing) crossings.push_back(&e);
  ASSERT_EQ(crossings.size(), 2u);
  for (const RawElement* e : crossings) {
    double miny = 1e9, maxy = -1e9;
    for (const auto& q : e->line) miny = std::min(miny, q.y()), maxy = std::max(maxy, q.y());
    EXPECT_NEAR(miny, -7.0, 0.25);  // kerb to kerb
    EXPECT_NEAR(maxy, 7.0, 0.25);
  }
}

TEST(ElementExtraction, NothingOnPlainAsphalt) {
  Patch p;
  p.FillRect({30, 15}, {-30, -15}, 60);
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  for (const auto& e : els) EXPECT_NE(e.cls, MapClass::kDivider);
  for (const auto& e : els) EXPECT_NE(e.cls, MapClass::kPedCrossing);
}

TEST(ElementExtraction, LinesEndingNearTheRangeEdgeAreExtendedWithGrowingGap) {
  Patch p;
  p.Line({-20, 1.75}, {26, 1.75}, 0.15, 220);  // stops 4 m before the front edge
  ExtractionOptions o = ShippedMapperOptions().extraction;
  o.extend_to_edge_m = 6.0;
  const auto els = ExtractElements(p.bev, p.grid, o);
  const RawElement* div = nullptr;
  for (const auto& e : els)
    if (e.cls == MapClass::kDivider) div = &e;
  ASSERT_NE(div, nullptr);
  // Ordered from back to front (principal axis points forward).
  EXPECT_LT(div->line.front().x(), div->line.back().x());
  EXPECT_EQ(div->end, EndKind::kExtended);
  EXPECT_NEAR(div->line.back().x(), 30.0, 1e-6);
  EXPECT_GT(div->gap_m.back(), 3.0);
  // 10 m from the back edge: not extended; a solid line whose paint stops in
  // seen ground ends there.
  EXPECT_EQ(div->start, EndKind::kVisible);
  EXPECT_NEAR(div->line.front().x(), -20.0, 0.3);
}

TEST(ElementExtraction, TheLastDashOfADashedLineIsNoVisibleEnd) {
  Patch p;
  for (double x = -20; x < 10; x += 9) p.Line({x, -1.75}, {x + 3, -1.75}, 0.15, 220);
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  const RawElement* div = nullptr;
  for (const auto& e : els)
    if (e.cls == MapClass::kDivider) div = &e;
  ASSERT_NE(div, nullptr);
  // The next dash may be hidden or too fine: neither end is a visible stop
  // (the back one, near the range edge, is continued to it).
  EXPECT_NE(div->start, EndKind::kVisible);
  EXPECT_EQ(div->end, EndKind::kEvidence);
}

TEST(ElementExtraction, DividersAreCutWhereTheDashPatternRestarts) {
  Patch p;
  p.Line({-30, 3.5}, {30, 3.5}, 0.15, 220);  // solid centre line on the ego's left
  for (double y : {-1.75, -5.25}) {
    for (double x = -30; x < 0; x += 9) p.Line({x, y}, {x + 3, y}, 0.15, 220);  // piece A
    for (double x = 5; x < 30; x += 9) p.Line({x, y}, {x + 3, y}, 0.15, 220);   // piece B at 5 m
  }
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  int ending = 0, starting = 0, dividers = 0;
  for (const auto& e : els) {
    if (e.cls != MapClass::kDivider) continue;
    ++dividers;
    const double lo = std::min(e.line.front().x(), e.line.back().x());
    const double hi = std::max(e.line.front().x(), e.line.back().x());
    ending += std::abs(hi - 5.0) < 0.5;
    starting += std::abs(lo - 5.0) < 0.5;
  }
  EXPECT_EQ(dividers, 6);  // three lines, each cut once
  EXPECT_EQ(ending, 3);
  EXPECT_EQ(starting, 3);
}

TEST(ElementExtraction, AChooserOfRoadCutsDecidesWhichAreMade) {
  Patch p;
  p.Line({-30, 3.5}, {30, 3.5}, 0.15, 220);
  for (double y : {-1.75, -5.25}) {
    for (double x = -30; x < 0; x += 9) p.Line({x, y}, {x + 3, y}, 0.15, 220);
    for (double x = 5; x < 30; x += 9) p.Line({x, y}, {x + 3, y}, 0.15, 220);
  }
  auto dividers = [](const std::vector<RawElement>& els) {
    int n = 0;
    for (const auto& e : els) n += e.cls == MapClass::kDivider;
    return n;
  };
  std::vector<RoadCut> seen;
  // A memory that has not confirmed the cut yet: no line is cut.
  const auto uncut = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction,
                                     [&](std::vector<RoadCut> found) {
                                       seen = found;
                                       return std::vector<RoadCut>{};
                                     });
  EXPECT_EQ(dividers(uncut), 3);
  ASSERT_FALSE(seen.empty());
  EXPECT_NEAR(seen.front().point.x(), 5.0, 0.5);
  EXPECT_TRUE(seen.front().corroborated);  // found on both dashed lines
  // A remembered cut the frame did not find is made as well.
  const auto extra = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction,
                                     [](std::vector<RoadCut> found) {
                                       found.push_back({{-20.0, 0.0}, {1.0, 0.0}, true});
                                       return found;
                                     });
  EXPECT_EQ(dividers(extra), 9);
}

TEST(Resample, EvenlySpacedOrderedVertices) {
  const std::vector<Eigen::Vector2d> l = {{0, 0}, {10, 0}, {10, 9}};
  const auto v = ResampleEvenly(l, false, 20);
  ASSERT_EQ(v.size(), 20u);
  EXPECT_NEAR((v.front() - l.front()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((v.back() - l.back()).norm(), 0.0, 1e-12);
  for (size_t i = 1; i < v.size(); ++i) {
    // Spacing 1 m along the path (chords shorter only at the corner).
    const double d = (v[i] - v[i - 1]).norm();
    EXPECT_LE(d, 1.0 + 1e-9);
    EXPECT_GT(d, 0.7);
  }
  const std::vector<Eigen::Vector2d> sq = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  const auto c = ResampleEvenly(sq, true, 16);
  ASSERT_EQ(c.size(), 16u);  // distinct points, perimeter / 16 apart
  EXPECT_NEAR((c[1] - c[0]).norm(), 1.0, 1e-9);
  EXPECT_NEAR((c[15] - c[0]).norm(), 1.0, 1e-9);
  EXPECT_NEAR(PolylineLength(sq, true), 16.0, 1e-12);
}

}  // namespace
}  // namespace mapunc::mapping

namespace mapunc::mapping {
namespace {

TEST(ElementExtraction, DashesOfNeighbouringLanesAreNoCrossing) {
  Patch p;
  // Four dashed lane lines 3.3 m apart whose dashes line up across the lanes (the
  // pattern starts afresh on every road piece), widened to 0.4 m as by blur.
  for (double y : {-4.95, -1.65, 1.65, 4.95})
    for (double x = -28; x < 28; x += 9) p.Line({x, y}, {x + 3, y}, 0.4, 220);
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  int dividers = 0;
  for (const auto& e : els) {
    EXPECT_NE(e.cls, MapClass::kPedCrossing) << "lane dashes taken for a zebra";
    dividers += e.cls == MapClass::kDivider;
  }
  EXPECT_EQ(dividers, 4);
}

TEST(ElementExtraction, ADividerEndsAtAZebraAndStartsAgainAfterIt) {
  Patch p;
  p.Line({-30, 1.75}, {30, 1.75}, 0.15, 220);  // a solid line painted through the zebra
  for (double y = -6.5; y <= 6.5; y += 1.0) p.Line({9.0, y}, {12.0, y}, 0.5, 225);
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  std::vector<const RawElement*> dividers;
  for (const auto& e : els)
    if (e.cls == MapClass::kDivider) dividers.push_back(&e);
  ASSERT_EQ(dividers.size(), 2u);
  for (const RawElement* d : dividers) {
    for (const auto& q : d->line)  // nothing of it inside the crossing (x 9..12)
      EXPECT_TRUE(q.x() < 9.0 - 0.1 || q.x() > 12.0 + 0.1) << q.x();
    EXPECT_LT(MeanAbsY(*d, 1.75), 0.1);
  }
}

}  // namespace
}  // namespace mapunc::mapping
