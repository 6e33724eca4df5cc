#include "mapping/element_extraction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mapping/evidence_score.hpp"
#include "mapping/radial_lines.hpp"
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

// Gaussian noise of `sigma` grey levels on every cell, from its own seed (the global cv RNG
// would make a test's noise depend on the tests run before it).
void AddGrain(Patch* p, double sigma, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(p->bev.gray.size(), CV_16SC1), gray16;
  rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
  p->bev.gray.convertTo(gray16, CV_16SC1);
  gray16 += noise;
  gray16.convertTo(p->bev.gray, CV_8UC1);
}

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
  // Away from the range edges (more than extend_to_edge_m), so no end is continued to them.
  for (double x = -10; x < 10; x += 9) p.Line({x, -1.75}, {x + 3, -1.75}, 0.15, 220);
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

namespace mapunc::mapping {
namespace {

// Real-road cases drawn on the BEV patch: what a camera sees of shadows,
// parked cars and kerbs without paint.

TEST(ElementExtraction, PaintOnWhereAZebraWasOnlyGrownToTheKerbIsNotCut) {
  // A zebra whose stripes were found on the right half of the road only (x 9..12,
  // y -6.5..-1); it is grown to the left kerb (y 7), across a solid lane line at
  // y = 3.5 whose paint goes on through it. A second line at y = -3.5 runs under
  // the stripes and stops there, as lane paint does at a zebra.
  Patch p;
  p.Line({-30, 3.5}, {30, 3.5}, 0.15, 220);
  p.Line({-30, -3.5}, {9.0, -3.5}, 0.15, 220);
  p.Line({12.0, -3.5}, {30, -3.5}, 0.15, 220);
  for (double y = -6.5; y <= -1.0; y += 1.0) p.Line({9.0, y}, {12.0, y}, 0.5, 225);
  auto pieces_at = [&](bool seen_stripes, double y) {
    ExtractionOptions o = ShippedMapperOptions().extraction;
    o.cut_at_seen_stripes = seen_stripes;
    int n = 0, crossings = 0;
    for (const RawElement& e : ExtractElements(p.bev, p.grid, o)) {
      crossings += e.cls == MapClass::kPedCrossing;
      n += e.cls == MapClass::kDivider && MeanAbsY(e, y) < 0.2;
    }
    EXPECT_EQ(crossings, 1);
    return n;
  };
  ASSERT_TRUE(ShippedMapperOptions().extraction.cut_at_seen_stripes);
  EXPECT_EQ(pieces_at(true, 3.5), 1);
  EXPECT_EQ(pieces_at(true, -3.5), 2);
  // The control: cut by the grown crossing, the line seen through it is cut too.
  EXPECT_EQ(pieces_at(false, 3.5), 2);
}

TEST(ElementExtraction, AShadowEdgeAcrossADividerIsNotADivider) {
  Patch p;
  p.FillRect({30, 7}, {-30, -7}, 95);          // sunlit asphalt
  p.Line({-30, 1.75}, {30, 1.75}, 0.15, 230);  // the divider
  // A building's shadow over the road beyond a diagonal edge that crosses the
  // divider; its edge is ragged (penumbra, foliage): sunlit teeth 1.2 m long
  // and 0.3 m deep along it, as thin and long as dashes.
  const Eigen::Vector2d a(-30, -5.0), b(30, 5.5);
  const Eigen::Vector2d d = (b - a).normalized(), n(-d.y(), d.x());
  for (int r = 0; r < p.grid.rows; ++r)
    for (int c = 0; c < p.grid.cols; ++c) {
      const Eigen::Vector2d q = p.grid.CellCentre(r, c);
      const double s = (q - a).dot(n), t = (q - a).dot(d);
      const bool tooth = std::fmod(t + 100.0, 2.5) < 1.2 && s > -0.3;
      if (s < 0 && !tooth) {
        uint8_t& v = p.bev.gray.at<uint8_t>(r, c);
        v = static_cast<uint8_t>(v * 0.45);
      }
    }
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  int on_divider = 0;
  for (const auto& e : els) {
    if (e.cls != MapClass::kDivider) continue;
    EXPECT_LT(MeanAbsY(e, 1.75), 0.3) << "a divider off the painted line (along the shadow edge)";
    on_divider += MeanAbsY(e, 1.75) < 0.3;
  }
  EXPECT_GE(on_divider, 1);
}

TEST(ElementExtraction, ALaneLineInABuildingsShadowIsFound) {
  // The ego's lane in the sun; beyond y = -3 m a building's shadow at 0.3 of the light over
  // the next lane and the pavement, with a lane line at y = -5 m: paint 70 grey levels over
  // the asphalt in the sun, 21 in the shadow (below the marking threshold).
  Patch p;
  p.Line({-30, 1.75}, {30, 1.75}, 0.15, 130);
  p.Line({-30, -5.0}, {30, -5.0}, 0.15, 130);
  for (int r = 0; r < p.grid.rows; ++r)
    for (int c = 0; c < p.grid.cols; ++c)
      if (p.grid.CellCentre(r, c).y() < -3.0) {
        uint8_t& v = p.bev.gray.at<uint8_t>(r, c);
        v = static_cast<uint8_t>(std::lround(v * 0.3));
      }
  AddGrain(&p, 3.0, 11);  // the camera's own noise, the same in sun and shadow
  auto dividers_near = [&](double shadow_gain_max, double y) {
    ExtractionOptions o = ShippedMapperOptions().extraction;
    o.shadow_gain_max = shadow_gain_max;
    int n = 0;
    for (const RawElement& e : ExtractElements(p.bev, p.grid, o))
      n += e.cls == MapClass::kDivider && MeanAbsY(e, y) < 0.3 &&
           PolylineLength(e.line, false) > 50.0;
    return n;
  };
  const double shipped = ShippedMapperOptions().extraction.shadow_gain_max;
  ASSERT_GT(shipped, 1.0);
  EXPECT_EQ(dividers_near(shipped, -5.0), 1);
  EXPECT_EQ(dividers_near(shipped, 1.75), 1);
  // The control: measured in the shadow's own light the line is lost.
  EXPECT_EQ(dividers_near(1.0, -5.0), 0);
  EXPECT_EQ(dividers_near(1.0, 1.75), 1);
}

// How much of the line lies within `tol` of the lateral offset y, at x > x_from.
double LengthNear(const RawElement& e, double y, double x_from, double tol = 0.3) {
  double len = 0.0;
  for (size_t k = 1; k < e.line.size(); ++k)
    if (e.line[k].x() > x_from && std::abs(e.line[k].y() - y) < tol)
      len += (e.line[k] - e.line[k - 1]).norm();
  return len;
}

TEST(ElementExtraction, ALaneLineDoesNotGoOnAsAnEdgeBrightOnOneSide) {
  // Ahead, a dashed lane line (1 m dashes every 3 m) at y = 1.75. Behind, 10 m on and
  // 0.45 m further left (near enough in line to join it), a bright line with a band as
  // bright 0.3 m beside it: brighter than the ground on one side only, as the edge of a
  // smear or a kerb stone is.
  Patch p;
  for (double x = 2.0; x < 28.0; x += 3.0) p.Line({x, 1.75}, {x + 1.0, 1.75}, 0.15, 130);
  p.Line({-28.0, 2.2}, {-8.0, 2.2}, 0.3, 130);
  p.Line({-28.0, 2.8}, {-8.0, 2.8}, 0.3, 135);
  AddGrain(&p, 3.0, 12);
  auto lane_lines = [&](bool paint_joins_paint) {
    ExtractionOptions o = ShippedMapperOptions().extraction;
    o.paint_joins_paint = paint_joins_paint;
    int n = 0;
    for (const RawElement& e : ExtractElements(p.bev, p.grid, o)) {
      n += e.cls == MapClass::kDivider && LengthNear(e, 1.75, 2.0) > 15.0;  // on the dashes
    }
    return n;
  };
  ASSERT_TRUE(ShippedMapperOptions().extraction.paint_joins_paint);
  EXPECT_EQ(lane_lines(true), 1);
  // The control: one chain of both, judged as a whole, is no lane line.
  EXPECT_EQ(lane_lines(false), 0);
}

TEST(ElementExtraction, ARowOfShortDashesIsALineThoughItsPaintAddsUpToLittle) {
  // A faint lane line of four 0.8 m dashes every 3 m (3.2 m of paint over 9.8 m), as
  // real lane lines of short dashes look; four such pieces in line at no one pitch
  // (gaps 2.2, 8.2 and 2.2 m); and a solid piece of as much paint.
  Patch p;
  for (double x = 8.0; x < 18.0; x += 3.0) p.Line({x, 0.0}, {x + 0.8, 0.0}, 0.15, 100);
  for (double x : {8.0, 11.0, 20.0, 23.0}) p.Line({x, -3.5}, {x + 0.8, -3.5}, 0.15, 100);
  p.Line({8.0, 3.5}, {11.2, 3.5}, 0.15, 100);
  AddGrain(&p, 3.0, 14);
  const ExtractionOptions shipped = ShippedMapperOptions().extraction;
  auto quality_near = [&](const ExtractionOptions& o, double y) {
    double q = -1.0;
    for (const RawElement& e : ExtractElements(p.bev, p.grid, o))
      if (e.cls == MapClass::kDivider && LengthNear(e, y, 7.0) > 3.5) q = std::max(q, e.quality);
    return q;
  };
  ExtractionOptions paint_only = shipped;
  paint_only.piece_evidence_m = 0.0;
  ASSERT_GT(shipped.piece_evidence_m, 0.0);
  // The dashes are reported; counted by their paint alone they were not.
  EXPECT_GE(quality_near(shipped, 0.0), shipped.min_quality);
  EXPECT_LT(quality_near(paint_only, 0.0), shipped.min_quality);
  // Pieces at no one pitch gain less: one of their three gaps is off the rhythm (1 m
  // per piece, so that neither reaches full evidence).
  ExtractionOptions per_metre = shipped;
  per_metre.piece_evidence_m = 1.0;
  auto gain = [&](double y) { return quality_near(per_metre, y) / quality_near(paint_only, y); };
  EXPECT_GT(gain(-3.5), 1.2);
  EXPECT_LT(gain(-3.5), gain(0.0) - 0.2);
  // One piece gains nothing: its evidence is its paint.
  EXPECT_DOUBLE_EQ(quality_near(shipped, 3.5), quality_near(paint_only, 3.5));
}

TEST(ElementExtraction, AShortPieceAcrossAGapJoinsOnlyALineItIsInLineWith) {
  // A dashed lane line at y = 0 from x = 8 m on; 17 m behind its first dash and 4 m to
  // the left, a short painted piece whose own direction (10 degrees off) points at that
  // dash. The dash's direction does not point back at it: they are not one line.
  Patch p;
  for (double x = 8.0; x < 28.0; x += 4.0) p.Line({x, 0.0}, {x + 1.5, 0.0}, 0.15, 130);
  const Eigen::Vector2d c(-9.0, 4.0), d(std::cos(-0.175), std::sin(-0.175));
  p.Line(c - 0.9 * d, c + 0.9 * d, 0.2, 130);
  AddGrain(&p, 3.0, 13);
  int on_line = 0, bridging = 0;
  for (const RawElement& e : ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction)) {
    if (e.cls != MapClass::kDivider) continue;
    double off = 0.0;  // across the unseen gap, off the lane line
    for (size_t k = 1; k < e.line.size(); ++k)
      if (std::abs(e.line[k].y()) > 0.5 && std::abs(e.line[k].x()) < 8.0)
        off += (e.line[k] - e.line[k - 1]).norm();
    on_line += LengthNear(e, 0.0, 8.0) > 15.0;
    bridging += off > 2.0;  // a divider towards the piece
  }
  EXPECT_EQ(on_line, 1);
  EXPECT_EQ(bridging, 0);
}

TEST(ElementExtraction, AParkedCarOverTheKerbLeavesTheBoundaryContinuousOrUnsure) {
  Patch p;
  // A car parked half on the pavement: bright body over the kerb at y = -7,
  // its dark shadow on the road beside it.
  p.FillRect({6.5, -5.6}, {2.0, -6.0}, 25);
  p.FillRect({6.5, -6.0}, {2.0, -8.0}, 200);
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  // Every metre of the kerb from x = -25 to 25 is covered by a boundary near
  // it; where the car hides the kerb, the covering points are bridged (gap_m
  // > 0, so their b grows) or at least the boundary does not leave the kerb.
  for (double x = -25.0; x <= 25.0; x += 1.0) {
    bool covered = false;
    double gap_under_car = 0.0;
    for (const auto& e : els) {
      if (e.cls != MapClass::kBoundary || MeanAbsY(e, -7.0) > 0.5) continue;
      for (size_t i = 0; i < e.line.size(); ++i)
        if (std::abs(e.line[i].x() - x) < 0.6 && std::abs(e.line[i].y() + 7.0) < 0.6) {
          covered = true;
          gap_under_car = std::max(gap_under_car, e.gap_m[i]);
        }
    }
    EXPECT_TRUE(covered) << "kerb not covered at x = " << x;
  }
  int near_kerb = 0;
  for (const auto& e : els) near_kerb += e.cls == MapClass::kBoundary && MeanAbsY(e, -7.0) < 0.5;
  EXPECT_EQ(near_kerb, 1) << "the kerb should be one boundary across the car";
}

TEST(ElementExtraction, AnUnpaintedKerbIsFound) {
  Patch p;
  // No kerb stone: the asphalt (60) meets a pavement only 30 grey levels
  // brighter on the left, and on the right a grass verge darker than the road.
  p.FillRect({30.0, 15.0}, {-30.0, 6.0}, 90);
  p.FillRect({30.0, -6.0}, {-30.0, -15.0}, 30);
  const auto els = ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction);
  int left = 0, right = 0;
  for (const auto& e : els) {
    if (e.cls == MapClass::kDivider) ADD_FAILURE() << "a road edge taken for a divider";
    if (e.cls != MapClass::kBoundary) continue;
    left += MeanAbsY(e, 6.0) < 0.3 && PolylineLength(e.line, false) > 50.0;
    right += MeanAbsY(e, -6.0) < 0.3 && PolylineLength(e.line, false) > 50.0;
  }
  EXPECT_EQ(left, 1);
  EXPECT_EQ(right, 1);
}

TEST(ElementExtraction, ALadderCrossingIsOneCrossingNotTwoDividers) {
  Patch p;
  // Boston's style: two 0.3 m rails across the road, 3 m apart, and 0.3 m rungs
  // between them every 1.2 m (the generator's --ladder-crossings draws the same).
  for (double x : {10.15, 12.85}) p.Line({x, -6.5}, {x, 6.5}, 0.3, 220);
  for (double y = -6.2; y < 6.3; y += 1.2) p.Line({10.0, y}, {13.0, y}, 0.3, 220);
  int crossings = 0;
  for (const RawElement& e : ExtractElements(p.bev, p.grid, ShippedMapperOptions().extraction)) {
    if (e.cls == MapClass::kDivider && AngleToHeading(e.line) > 1.0)
      ADD_FAILURE() << "a rail taken for a divider across the road";
    if (e.cls != MapClass::kPedCrossing) continue;
    ++crossings;
    double xlo = 1e9, xhi = -1e9;
    for (const auto& q : e.line) xlo = std::min(xlo, q.x()), xhi = std::max(xhi, q.x());
    EXPECT_NEAR(xlo, 10.0, 0.3);
    EXPECT_NEAR(xhi, 13.0, 0.3);
    EXPECT_GT(e.quality, 0.5);
  }
  EXPECT_EQ(crossings, 1);
}

TEST(ElementExtraction, ATextureEdgeIsAWeakerRoadEdgeThanAKerb) {
  Patch p;
  // Left: pavement 45 grey levels above the asphalt; right: ground only 24
  // above it (worn asphalt to gravel, a shadow's fringe). The region's
  // threshold here is 18.75 (road_contrast 25 x the asphalt's 60 / 80).
  p.FillRect({30.0, 15.0}, {-30.0, 6.0}, 105);
  p.FillRect({30.0, -6.0}, {-30.0, -15.0}, 84);
  const MapperOptions o = ShippedMapperOptions();
  double kerb = -1.0, texture = -1.0, kerb_score = 0.0, texture_score = 0.0;
  for (const RawElement& e : ExtractElements(p.bev, p.grid, o.extraction)) {
    if (e.cls != MapClass::kBoundary || PolylineLength(e.line, false) < 50.0) continue;
    const double score = EvidenceScore(e, o.score, o.uncertainty.crossing_grown_free_m);
    if (MeanAbsY(e, 6.0) < 0.3) kerb = e.edge_step, kerb_score = score;
    if (MeanAbsY(e, -6.0) < 0.3) texture = e.edge_step, texture_score = score;
  }
  EXPECT_NEAR(kerb, 45.0 / 18.75, 0.1);
  EXPECT_NEAR(texture, 24.0 / 18.75, 0.1);
  EXPECT_GT(kerb_score, 0.0);
  EXPECT_LT(texture_score, 0.5 * kerb_score);
}

TEST(ElementExtraction, AFaintLineThroughRoughGroundScoresBelowTheSameLineOnAsphalt) {
  // Two equal lines (+40 over the asphalt), one through a verge of gravel: specks below
  // and above the marking threshold (the real frames' false dividers wiggle through such).
  Patch p;
  AddGrain(&p, 3.0, 3);
  cv::RNG rng(5);
  for (int r = 0; r < p.grid.rows; ++r)
    for (int c = 0; c < p.grid.cols; ++c) {
      const Eigen::Vector2d g = p.grid.CellCentre(r, c);
      if (g.y() > -5.0 && g.y() < -1.0 && rng.uniform(0.0, 1.0) < 0.3)
        p.bev.gray.at<uint8_t>(r, c) += rng.uniform(0.0, 1.0) < 0.8 ? 12 : 30;
    }
  p.Line({-30, 3.0}, {30, 3.0}, 0.15, 100);
  p.Line({-30, -3.0}, {30, -3.0}, 0.15, 100);
  auto quality_near = [&](double window_m, double y) {
    ExtractionOptions o = ShippedMapperOptions().extraction;
    o.texture_window_m = window_m;
    o.shadow_gain_max = 1.0;  // the texture term alone (the shadow gain has its own test)
    double best = 0.0;
    for (const RawElement& e : ExtractElements(p.bev, p.grid, o))
      if (e.cls == MapClass::kDivider && MeanAbsY(e, y) < 0.3) best = std::max(best, e.quality);
    return best;
  };
  const double smooth = quality_near(3.0, 3.0), rough = quality_near(3.0, -3.0);
  ASSERT_GT(smooth, 0.0);
  EXPECT_LT(rough, 0.6 * smooth);
  // The control: by the BEV-wide noise alone the two are alike.
  EXPECT_NEAR(quality_near(0.0, 3.0), smooth, 0.05);
  EXPECT_GT(quality_near(0.0, -3.0), 0.8 * quality_near(0.0, 3.0));
}

}  // namespace
}  // namespace mapunc::mapping
