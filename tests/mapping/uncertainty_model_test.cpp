#include "mapping/uncertainty_model.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "mapping/ground_renderer.hpp"
#include "mapping/vectorization.hpp"
#include "tests/support/shipped_config.hpp"

namespace mapunc::mapping {
namespace {

using mapunc::testing::ShippedMapperOptions;

struct Fixture {
  MapperOptions opt = ShippedMapperOptions();
  BevGrid grid = BevGrid::Make(60.0, 30.0, 0.15);
  GroundLookup lookup{NuScenesRig(), grid, opt.bev, opt.uncertainty};
  BevImage bev;
  Fixture() {
    bev.gray = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(60));
    bev.observed = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(0));
    bev.camera = cv::Mat(grid.rows, grid.cols, CV_8SC1, cv::Scalar(-1));
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) {
        const auto& cell = lookup.Cell(r, c);
        if (cell.best.camera < 0) continue;
        bev.observed.at<uint8_t>(r, c) = 255;
        bev.camera.at<int8_t>(r, c) = cell.best.camera;
      }
  }
  void Paint(double x0, double x1, double y, int gray) {
    const Eigen::Vector2d a = grid.ToGrid({x0, y + 0.075}), b = grid.ToGrid({x1, y - 0.075});
    cv::rectangle(bev.gray, cv::Point(static_cast<int>(a.y()), static_cast<int>(a.x())),
                  cv::Point(static_cast<int>(b.y()), static_cast<int>(b.x())), cv::Scalar(gray),
                  cv::FILLED);
  }
  const RawElement* Divider(const std::vector<RawElement>& els) {
    for (const auto& e : els)
      if (e.cls == MapClass::kDivider && std::abs(e.line.front().y() - 1.75) < 0.3) return &e;
    return nullptr;
  }
};

// Mean b across the line (these lines run along x): where the evidence's
// localisation shows (along a line b is set by its piece ends).
double MeanB(const VectorElement& e, double x0, double x1) {
  double s = 0;
  int n = 0;
  for (const auto& v : e.element.vertices)
    if (v.x >= x0 && v.x <= x1) s += v.b_y, ++n;
  return n ? s / n : -1.0;
}

// With the shipped calibration: the factors scale how well what was seen is
// localised (the across-divider factor is ~0.04), not what missing evidence
// adds, so a vertex interpolated across 10 m without paint is far less sure
// than the same vertex on a line seen throughout.
TEST(UncertaintyModel, BGrowsWhereEvidenceIsRemovedFromPartOfALine) {
  Fixture full, cut;
  full.Paint(-28, 28, 1.75, 220);
  cut.Paint(-28, 10, 1.75, 220);
  cut.Paint(20, 28, 1.75, 220);  // 10 m without paint, still joined as one line
  const auto ef = ExtractElements(full.bev, full.grid, full.opt.extraction);
  const auto ec = ExtractElements(cut.bev, cut.grid, cut.opt.extraction);
  const RawElement* rf = full.Divider(ef);
  const RawElement* rc = cut.Divider(ec);
  ASSERT_NE(rf, nullptr);
  ASSERT_NE(rc, nullptr);
  const VectorElement vf = Vectorize(*rf, 20, full.lookup, full.bev, full.opt.uncertainty);
  const VectorElement vc = Vectorize(*rc, 20, cut.lookup, cut.bev, cut.opt.uncertainty);
  const double in_gap_full = MeanB(vf, 12.0, 18.0), in_gap_cut = MeanB(vc, 12.0, 18.0);
  ASSERT_GT(in_gap_full, 0);
  ASSERT_GT(in_gap_cut, 0);
  // Between 12 and 18 m the nearest paint is 2-5 m away (1-4 m beyond its
  // 1 m bin): interpolated, a quarter of gap_b_per_m per metre, in quadrature.
  const double gap_b = 0.25 * full.opt.uncertainty.gap_b_per_m * 1.0;
  EXPECT_GT(in_gap_cut * in_gap_cut - in_gap_full * in_gap_full, gap_b * gap_b);
  EXPECT_GT(in_gap_cut, 1.3 * in_gap_full);
  // Away from the gap the evidence is the same, and so is b (within 30 %).
  const double away_full = MeanB(vf, -20.0, -5.0), away_cut = MeanB(vc, -20.0, -5.0);
  EXPECT_NEAR(away_cut, away_full, 0.3 * away_full);
}

// A straight divider from x = 0 to 20 m at `y`, both ends at the range edge.
RawElement StraightDivider(double y) {
  RawElement e;
  e.cls = MapClass::kDivider;
  for (double x = 0; x <= 20 + 1e-9; x += 0.5) e.line.emplace_back(x, y), e.gap_m.push_back(0);
  e.start = e.end = EndKind::kRangeEdge;
  return e;
}

TEST(UncertaintyModel, TheCalibrationScalesTheMeasuredPartOnlyNotTheGap) {
  Fixture f;
  const RawElement e = StraightDivider(1.75);
  VertexContext v;
  v.position = {12.0, 1.75};
  v.t = 0.6;
  v.gap_m = 8.0;
  v.extrapolated = true;
  const UncertaintyOptions& o = f.opt.uncertainty;
  const VertexCovarianceParts parts = VertexCovarianceSplit(f.lookup, f.bev, e, v, o);
  const double gap_var = 2.0 * std::pow(o.gap_b_per_m * 8.0, 2);
  EXPECT_NEAR(parts.missing(1, 1), gap_var, 1e-9);  // y: across the line
  const Eigen::Matrix2d scale = CalibrationScale(e, v.tangent, o);
  const Eigen::Matrix2d cal = CalibratedCovariance(parts, scale);
  EXPECT_NEAR(cal(1, 1),
              o.calibration_factor * o.calibration_factor * parts.measured(1, 1) + gap_var, 1e-9);
  EXPECT_TRUE(
      (parts.measured + parts.missing).isApprox(VertexCovariance(f.lookup, f.bev, e, v, o)));
}

// The rig's pose prior: scaled with the measured part as shipped (the factors
// were fitted on drives whose rig never moves), or left whole beside the gap
// terms where the drives have body motion ("Body motion" in docs/mapper.md).
TEST(UncertaintyModel, ThePosePriorIsScaledOnlyWhenAskedTo) {
  Fixture f;
  const RawElement e = StraightDivider(3.5);
  VertexContext v;
  v.position = {18.0, 3.5};  // far enough ahead that the pitch prior is metres along the ray
  v.t = 0.9;
  UncertaintyOptions o = f.opt.uncertainty;
  o.scale_pose_prior = true;
  const VertexCovarianceParts scaled = VertexCovarianceSplit(f.lookup, f.bev, e, v, o);
  o.scale_pose_prior = false;
  const VertexCovarianceParts whole = VertexCovarianceSplit(f.lookup, f.bev, e, v, o);
  // The same total before calibration; only where it sits differs.
  EXPECT_TRUE((scaled.measured + scaled.missing).isApprox(whole.measured + whole.missing, 1e-9));
  EXPECT_NEAR(scaled.missing.norm(), 0.0, 1e-12);
  const Eigen::Matrix2d pose = whole.missing;
  EXPECT_GT(pose(0, 0), 0.01);  // pitch at 18 m: tenths of a metre along the ray
  // Calibrated, the across factor (~0.04) shrinks the prior to nothing in
  // one case and leaves it whole in the other.
  const Eigen::Matrix2d scale = CalibrationScale(e, v.tangent, o);
  const double across_scaled = CalibratedCovariance(scaled, scale)(1, 1);
  const double across_whole = CalibratedCovariance(whole, scale)(1, 1);
  EXPECT_GT(across_whole, across_scaled + 0.9 * pose(1, 1));
}

TEST(UncertaintyModel, BGrowsWithDistanceFromTheCamera) {
  Fixture f;
  f.Paint(-28, 28, 1.75, 220);
  const auto els = ExtractElements(f.bev, f.grid, f.opt.extraction);
  const RawElement* r = f.Divider(els);
  ASSERT_NE(r, nullptr);
  RawElement line = *r;
  line.start = line.end = EndKind::kRangeEdge;  // isolate the geometric part
  f.opt.uncertainty.piece_b_per_m = f.opt.uncertainty.anchored_piece_b_per_m = 0.0;
  VertexContext near, far;
  near.position = {9.0, 1.75};  // nearer than ~6.5 m ahead the front camera sees no ground
  far.position = {24.0, 1.75};
  const Eigen::Matrix2d cn = VertexCovariance(f.lookup, f.bev, line, near, f.opt.uncertainty);
  const Eigen::Matrix2d cf = VertexCovariance(f.lookup, f.bev, line, far, f.opt.uncertainty);
  // Along the viewing ray (x here) the ground error grows ~ d^2.
  EXPECT_GT(cf(0, 0), 4.0 * cn(0, 0));
  EXPECT_GT(cf(1, 1), cn(1, 1));
}

TEST(UncertaintyModel, LongerDividersGetMoreAlongLineBForUnseenPieceEnds) {
  Fixture f;
  auto line = [](double x0, double x1, MapClass cls) {
    RawElement e;
    e.cls = cls;
    for (double x = x0; x <= x1 + 1e-9; x += 0.5)
      e.line.emplace_back(x, 1.75), e.gap_m.push_back(0);
    e.start = e.end = EndKind::kRangeEdge;
    return e;
  };
  VertexContext v;
  v.position = {12.0, 1.75};
  v.t = 0.5;
  const auto& o = f.opt.uncertainty;
  const double short_x =
      VertexCovariance(f.lookup, f.bev, line(7, 17, MapClass::kDivider), v, o)(0, 0);
  const double long_x =
      VertexCovariance(f.lookup, f.bev, line(-28, 28, MapClass::kDivider), v, o)(0, 0);
  const double kerb_x =
      VertexCovariance(f.lookup, f.bev, line(-28, 28, MapClass::kBoundary), v, o)(0, 0);
  EXPECT_GT(long_x, short_x + 2.0 * std::pow(o.anchored_piece_b_per_m * 40.0,
                                             2));  // along x: along the line
  EXPECT_LT(kerb_x, 0.5 * long_x);                 // boundaries are not split per piece
}

TEST(UncertaintyModel, AnUnseenPieceEndMovesADividerFromItsFreeEndNotFromItsRangeEdge) {
  Fixture f;
  RawElement e;
  e.cls = MapClass::kDivider;
  for (double x = -28; x <= 12 + 1e-9; x += 0.5) e.line.emplace_back(x, 1.75), e.gap_m.push_back(0);
  e.start = EndKind::kRangeEdge;  // the ground truth is clipped here too
  e.end = EndKind::kEvidence;
  UncertaintyOptions o = f.opt.uncertainty;
  o.end_b_m = 0.0;  // isolate the piece term
  UncertaintyOptions no_piece = o;
  no_piece.piece_b_per_m = 0.0;
  const auto along = [&](const RawElement& el, double t, const UncertaintyOptions& opt) {
    VertexContext v;
    v.position = {-28.0 + 40.0 * t, 1.75};
    v.t = t;
    return VertexCovariance(f.lookup, f.bev, el, v, opt)(0, 0);  // x = along the line
  };
  const double piece_var = 2.0 * std::pow(o.piece_b_per_m * 40.0, 2);
  EXPECT_NEAR(along(e, 0.0, o), along(e, 0.0, no_piece), 1e-9);
  EXPECT_NEAR(along(e, 1.0, o) - along(e, 1.0, no_piece), piece_var, 1e-6 * piece_var);
  EXPECT_NEAR(along(e, 0.5, o) - along(e, 0.5, no_piece), 0.25 * piece_var, 1e-6 * piece_var);
  // Reversed, the free end is the start.
  std::swap(e.start, e.end);
  EXPECT_NEAR(along(e, 1.0, o), along(e, 1.0, no_piece), 1e-9);
  // Both ends free: either may move, the whole line carries the term.
  e.start = EndKind::kEvidence;
  EXPECT_NEAR(along(e, 0.0, o) - along(e, 0.0, no_piece), piece_var, 1e-6 * piece_var);
}

TEST(UncertaintyModel, LowContrastEvidenceAndUnseenGroundGetLargerB) {
  Fixture f;
  RawElement e;
  e.cls = MapClass::kPedCrossing;
  e.closed = true;
  e.spread_m = 0.05;
  VertexContext v;
  v.position = {12.0, 0.0};
  e.snr = 16.0;
  const Eigen::Matrix2d bright = VertexCovariance(f.lookup, f.bev, e, v, f.opt.uncertainty);
  e.snr = 2.0;  // a dark (night) image: contrast over noise is low
  const Eigen::Matrix2d dark = VertexCovariance(f.lookup, f.bev, e, v, f.opt.uncertainty);
  EXPECT_GT(dark(0, 0), 1.5 * bright(0, 0));
  f.bev.observed.setTo(0);
  v.extrapolated = true;  // continued into ground no camera saw
  const Eigen::Matrix2d unseen = VertexCovariance(f.lookup, f.bev, e, v, f.opt.uncertainty);
  const Eigen::Vector2d b = ScaleFromCovariance(unseen, f.opt.uncertainty);
  EXPECT_GE(b.x(), f.opt.uncertainty.unobserved_b_m);
  EXPECT_GE(b.y(), f.opt.uncertainty.unobserved_b_m);
}

TEST(UncertaintyModel, ARoadEdgeWithAFaintStepGetsALargerB) {
  Fixture f;
  RawElement e;
  e.cls = MapClass::kBoundary;
  e.spread_m = 0.05;
  e.line = {{5.0, 4.0}, {20.0, 4.0}};
  VertexContext v;
  v.position = {12.0, 4.0};
  v.tangent = {1.0, 0.0};
  auto across = [&](double step) {
    e.edge_step = step;
    return VertexCovariance(f.lookup, f.bev, e, v, f.opt.uncertainty)(1, 1);
  };
  const double kerb = across(2.5), unmeasured = across(0.0), faint = across(1.1);
  EXPECT_NEAR(unmeasured, kerb, 1e-12);  // at or above the reference: as in a clean image
  EXPECT_GT(faint, 1.25 * kerb);         // the camera's localisation x 1.8, the spread x 1.35
}

TEST(UncertaintyModel, ACrossingsEndsAlongItsLongAxisAreLessSureThanItsEdges) {
  Fixture f;
  RawElement e;  // a zebra across the ego's road: 3 m along x, 12 m across it
  e.cls = MapClass::kPedCrossing;
  e.closed = true;
  e.spread_m = 0.05;
  e.line = {{10, -6}, {13, -6}, {13, 6}, {10, 6}};
  e.gap_m.assign(4, 0.0);
  UncertaintyOptions o = f.opt.uncertainty;
  o.crossing_extent_b_m = 0.6;
  UncertaintyOptions no_extent = o;
  no_extent.crossing_extent_b_m = 0.0;
  const VectorElement with = Vectorize(e, 20, f.lookup, f.bev, o);
  const VectorElement without = Vectorize(e, 20, f.lookup, f.bev, no_extent);
  ASSERT_EQ(with.cov.size(), without.cov.size());
  const double k = o.closed_calibration_factor;
  for (size_t i = 0; i < with.cov.size(); ++i) {
    const Eigen::Matrix2d added = with.cov[i] - without.cov[i];
    EXPECT_NEAR(added(1, 1), k * k * 2.0 * 0.36, 1e-9) << "vertex " << i;  // along the long axis
    EXPECT_NEAR(added(0, 0), 0.0, 1e-9) << "vertex " << i;
    EXPECT_GT(with.element.vertices[i].b_y, with.element.vertices[i].b_x) << "vertex " << i;
  }
}

TEST(UncertaintyModel, ScaleFromCovarianceIsTheLaplaceScaleAndClamps) {
  UncertaintyOptions o = ShippedMapperOptions().uncertainty;
  Eigen::Matrix2d cov;
  cov << 2 * 0.04, 0, 0, 2 * 0.25;  // b = 0.2, 0.5
  const Eigen::Vector2d b = ScaleFromCovariance(cov, o);
  EXPECT_NEAR(b.x(), 0.2, 1e-12);
  EXPECT_NEAR(b.y(), 0.5, 1e-12);
  o.max_b_m = 0.4;
  o.min_b_m = 0.3;
  EXPECT_NEAR(ScaleFromCovariance(cov, o).x(), 0.3, 1e-12);
  EXPECT_NEAR(ScaleFromCovariance(cov, o).y(), 0.4, 1e-12);
}

TEST(UncertaintyModel, CalibrationScalesAlongAndAcrossPerClassAndClosedIsotropically) {
  UncertaintyOptions o = ShippedMapperOptions().uncertainty;
  o.along_calibration_factor = 2.0;
  o.calibration_factor = 0.5;
  o.boundary_calibration_factor = 0.25;
  o.closed_calibration_factor = 3.0;
  const Eigen::Vector2d tangent = Eigen::Vector2d(1, 1).normalized();
  const Eigen::Vector2d normal(-tangent.y(), tangent.x());
  RawElement divider;
  divider.cls = MapClass::kDivider;
  const Eigen::Matrix2d s = CalibrationScale(divider, tangent, o);
  EXPECT_TRUE((s * tangent).isApprox(2.0 * tangent));
  EXPECT_TRUE((s * normal).isApprox(0.5 * normal));
  RawElement boundary = divider;
  boundary.cls = MapClass::kBoundary;
  EXPECT_TRUE((CalibrationScale(boundary, tangent, o) * normal).isApprox(0.25 * normal));
  EXPECT_TRUE((CalibrationScale(boundary, tangent, o) * tangent).isApprox(2.0 * tangent));
  RawElement crossing = divider;
  crossing.cls = MapClass::kPedCrossing;
  crossing.closed = true;
  EXPECT_TRUE(CalibrationScale(crossing, tangent, o).isApprox(3.0 * Eigen::Matrix2d::Identity()));
}

TEST(ClassProbabilities, SumToOneAndFavourTheDetectedClass) {
  for (int c = 0; c < kNumMapClasses; ++c) {
    for (double q : {0.0, 0.5, 1.0}) {
      const auto p = ClassProbabilities(static_cast<MapClass>(c), q);
      double s = 0;
      for (double x : p) s += x;
      EXPECT_NEAR(s, 1.0, 1e-12);
      for (int k = 0; k < kNumMapClasses; ++k) {
        if (k != c) {
          EXPECT_GT(p[c], p[k]);
        }
      }
    }
  }
}

}  // namespace
}  // namespace mapunc::mapping

namespace mapunc::mapping {
namespace {

TEST(UncertaintyModel, ADividerAnchoredAtBothEndsHoldsAPieceEndOnlyBeyondAPiecesLength) {
  Fixture f;
  auto line = [](double x0, double x1) {
    RawElement e;
    e.cls = MapClass::kDivider;
    for (double x = x0; x <= x1 + 1e-9; x += 0.5)
      e.line.emplace_back(x, 1.75), e.gap_m.push_back(0);
    e.start = EndKind::kRangeEdge;
    e.end = EndKind::kAtCrossing;  // ends at a zebra, as its ground truth does
    return e;
  };
  UncertaintyOptions o = f.opt.uncertainty;
  o.anchored_piece_b_per_m = 0.06;
  o.piece_free_length_m = 12.5;
  o.crossing_end_b_m = 0.0;
  UncertaintyOptions no_piece = o;
  no_piece.anchored_piece_b_per_m = 0.0;
  VertexContext v;
  v.position = {-25.0, 1.75};
  v.t = 0.5;
  const auto along = [&](const RawElement& e, const UncertaintyOptions& opt) {
    return VertexCovariance(f.lookup, f.bev, e, v, opt)(0, 0);
  };
  // 10 m: shorter than a piece, no term; 40 m: 0.06 x (40 - 12.5) along the line.
  EXPECT_NEAR(along(line(-30, -20), o), along(line(-30, -20), no_piece), 1e-12);
  const double var = 2.0 * std::pow(0.06 * 27.5, 2);
  EXPECT_NEAR(along(line(-30, 10), o) - along(line(-30, 10), no_piece), var, 1e-6 * var);
}

TEST(UncertaintyModel, WithoutAlongGeometryAnOpenLinesGeometryActsAcrossItOnly) {
  Fixture f;
  RawElement e;
  e.cls = MapClass::kDivider;
  for (double x = 5; x <= 25 + 1e-9; x += 0.5) e.line.emplace_back(x, 1.75), e.gap_m.push_back(0);
  e.start = e.end = EndKind::kRangeEdge;
  UncertaintyOptions o = f.opt.uncertainty;
  o.piece_b_per_m = o.anchored_piece_b_per_m = 0.0;
  VertexContext v;
  v.position = {22.0, 1.75};  // far ahead: the front camera's ray runs along the line
  v.t = 0.85;
  UncertaintyOptions across_only = o;
  across_only.along_geometry = false;
  const Eigen::Matrix2d full = VertexCovariance(f.lookup, f.bev, e, v, o);
  const Eigen::Matrix2d across = VertexCovariance(f.lookup, f.bev, e, v, across_only);
  EXPECT_GT(full(0, 0), 4.0 * across(0, 0));     // along the line (x): the ray's depth error
  EXPECT_NEAR(full(1, 1), across(1, 1), 1e-12);  // across it: the same
  EXPECT_NEAR(across(0, 1), 0.0, 1e-12);
  o.along_floor_b_m = 0.2;
  across_only.along_floor_b_m = 0.2;
  EXPECT_NEAR(VertexCovariance(f.lookup, f.bev, e, v, across_only)(0, 0) - across(0, 0), 2.0 * 0.04,
              1e-9);
}

}  // namespace
}  // namespace mapunc::mapping

namespace mapunc::mapping {
namespace {

TEST(UncertaintyModel, ACrossingGrownOverHiddenStripesOrWithoutAKerbEndsLessSurely) {
  Fixture f;
  RawElement e;  // a zebra across the ego's road: 3 m along x, 12 m across it
  e.cls = MapClass::kPedCrossing;
  e.closed = true;
  e.line = {{10, -6}, {13, -6}, {13, 6}, {10, 6}};
  e.gap_m.assign(4, 0.0);
  UncertaintyOptions o = f.opt.uncertainty;
  o.crossing_extent_b_m = 0.5;
  o.crossing_grown_b_per_m = 0.4;
  o.crossing_grown_free_m = 1.0;
  o.crossing_open_end_b_m = 0.7;
  VertexContext v;
  v.position = {13.0, 0.0};
  v.long_axis = {0.0, 1.0};
  const auto extent_var = [&](double grown_m, int open_ends) {
    RawElement c = e;
    c.grown_m = grown_m;
    c.open_ends = open_ends;
    return VertexCovariance(f.lookup, f.bev, c, v, o)(1, 1);  // y: the long axis
  };
  const double base = extent_var(0.0, 0);
  EXPECT_NEAR(extent_var(1.0, 0), base, 1e-12);  // the usual gap to the kerbs
  EXPECT_NEAR(extent_var(3.0, 0) - base, 2.0 * std::pow(0.4 * 2.0, 2), 1e-9);
  EXPECT_NEAR(extent_var(9.0, 0), extent_var(4.0, 0), 1e-12);  // counted up to 3 m beyond
  EXPECT_NEAR(extent_var(0.0, 2) - base, 2.0 * 2 * 0.49, 1e-9);
  RawElement c = e;
  c.grown_m = 5.0;
  EXPECT_NEAR(VertexCovariance(f.lookup, f.bev, c, v, o)(0, 0),
              VertexCovariance(f.lookup, f.bev, e, v, o)(0, 0), 1e-12);  // not across it
}

}  // namespace
}  // namespace mapunc::mapping
