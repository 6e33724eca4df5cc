#include "metrics/map_evaluator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mapunc::metrics {
namespace {

MapElement Element(MapClass cls, const Points2& points, bool closed, double score = 0.9,
                   double b = 0.1, double prob = 1.0) {
  MapElement e;
  e.class_probs.fill((1.0 - prob) / (kNumMapClasses - 1));
  e.class_probs[static_cast<int>(cls)] = prob;
  e.score = score;
  e.closed = closed;
  for (const auto& p : points) e.vertices.push_back({p.x(), p.y(), b, b});
  return e;
}

std::vector<MapElement> Scene() {
  return {Element(MapClass::kDivider, {{-20, 1.75}, {25, 1.75}}, false),
          Element(MapClass::kBoundary, {{-25, -5.0}, {25, -5.5}}, false),
          Element(MapClass::kBoundary, {{-25, 8.0}, {5, 8.0}, {20, 12.0}}, false),
          Element(MapClass::kPedCrossing, {{10, -5}, {14, -5}, {14, 8}, {10, 8}}, true)};
}

double SampleLaplace(std::mt19937_64& rng, double b) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  double x = u(rng);
  while (x == -0.5) x = u(rng);
  return -b * (x < 0 ? -1.0 : 1.0) * std::log(1.0 - 2.0 * std::abs(x));
}

// The ground truth as a mapper would report it: 20 vertices per element, means drawn from a
// Laplace around the truth with scale `true_b`, claiming scale `claimed_b`.
VectorMap NoisyPrediction(const std::vector<MapElement>& gt, double true_b, double claimed_b,
                          std::mt19937_64& rng) {
  VectorMap map;
  for (const auto& g : gt) {
    Points2 pts;
    for (const auto& v : g.vertices) pts.emplace_back(v.x, v.y);
    Points2 exact;
    if (g.closed) {
      const double perimeter = PolylineLength(pts, true);
      const double start = std::uniform_real_distribution<double>(0, perimeter)(rng);
      for (int k = 0; k < 20; ++k)
        exact.push_back(PointAtArcLength(pts, true, start + perimeter * k / 20));
    } else {
      exact = ResampleEvenly(pts, 20, false);
    }
    MapElement e = g;
    e.vertices.clear();
    for (const auto& p : exact)
      e.vertices.push_back({p.x() + SampleLaplace(rng, true_b), p.y() + SampleLaplace(rng, true_b),
                            claimed_b, claimed_b});
    map.elements.push_back(e);
  }
  return map;
}

TEST(MapEvaluator, PerfectMapHasMapOneAndJsonCarriesTheContractKeys) {
  MapEvaluator eval;
  VectorMap pred;
  pred.elements = Scene();
  eval.AddFrame(pred, Scene(), "day");
  const MapEvalReport r = eval.Report();
  EXPECT_DOUBLE_EQ(r.ap.map, 1.0);
  EXPECT_TRUE(std::isnan(r.ap.map_with_centerline));  // no centerline ground truth
  EXPECT_EQ(r.matched_elements, 4);
  const nlohmann::json j = ToJson(r);
  EXPECT_DOUBLE_EQ(j["mAP"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["AP"]["divider"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["AP"]["ped_crossing"].get<double>(), 1.0);
  EXPECT_TRUE(j["AP"].find("centerline") == j["AP"].end());
  EXPECT_DOUBLE_EQ(j["by_condition"]["day"]["mAP"].get<double>(), 1.0);
  EXPECT_TRUE(j["calibration"]["coverage_50"].is_number());
  EXPECT_TRUE(j["calibration"]["x"]["nll"].is_number());
  EXPECT_TRUE(j["b_by_distance"].contains("0-10"));
  EXPECT_TRUE(j["b_by_distance"].contains("20-30"));
  EXPECT_NEAR(j["b_by_condition"]["day"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(j["b_by_class"]["boundary"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(j["b_by_condition_class"]["day"]["ped_crossing"].get<double>(), 0.1, 1e-12);
  EXPECT_FALSE(FormatTable(r).empty());
}

TEST(MapEvaluator, ScoresSplitIntoMatchedAndUnmatchedAtOneMetreOverallAndPerClass) {
  // Three elements on their ground truth (scores 0.9, 0.8, 0.7); the crossing 1.8 m off in x
  // and in y (no match at 1.0 m: unmatched, score 0.6); two invented lines (a divider 0.2, a
  // boundary 0.1) where there is no ground truth.
  std::vector<MapElement> pred = Scene();
  pred[0].score = 0.9;
  pred[1].score = 0.8;
  pred[2].score = 0.7;
  pred[3].score = 0.6;
  for (auto& v : pred[3].vertices) v.x += 1.8, v.y += 1.8;
  pred.push_back(Element(MapClass::kDivider, {{-20, 14.0}, {20, 14.0}}, false, 0.2));
  pred.push_back(Element(MapClass::kBoundary, {{-20, -13.0}, {20, -13.0}}, false, 0.1));
  MapEvaluator eval;
  VectorMap map;
  map.elements = pred;
  eval.AddFrame(map, Scene(), "day");
  const MapEvalReport r = eval.Report();
  EXPECT_EQ(r.score.matched.count, 3);
  EXPECT_EQ(r.score.unmatched.count, 3);
  EXPECT_NEAR(r.score.matched.Mean(), (0.9 + 0.8 + 0.7) / 3, 1e-12);
  EXPECT_NEAR(r.score.unmatched.Mean(), (0.6 + 0.2 + 0.1) / 3, 1e-12);
  const nlohmann::json j = ToJson(r);
  EXPECT_NEAR(j["score"]["matched_mean"].get<double>(), 0.8, 1e-12);
  EXPECT_NEAR(j["score"]["unmatched_mean"].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(j["score_by_class"]["divider"]["matched_mean"].get<double>(), 0.9, 1e-12);
  EXPECT_NEAR(j["score_by_class"]["divider"]["unmatched_mean"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(j["score_by_class"]["boundary"]["matched_mean"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(j["score_by_class"]["boundary"]["unmatched_mean"].get<double>(), 0.1, 1e-12);
  // The crossing matched nothing at 1.0 m: no matched mean, which is null rather than 0.
  EXPECT_TRUE(j["score_by_class"]["ped_crossing"]["matched_mean"].is_null());
  EXPECT_NEAR(j["score_by_class"]["ped_crossing"]["unmatched_mean"].get<double>(), 0.6, 1e-12);
  EXPECT_FALSE(j["score_by_class"].contains("centerline"));  // no centerline predicted
}

TEST(MapEvaluator, ClassIsTheMostProbableAndConfidenceIsScoreTimesProbability) {
  MapElement e = Element(MapClass::kBoundary, {{0, 0}, {10, 0}}, false, 0.8, 0.1, 0.6);
  EXPECT_EQ(e.Label(), MapClass::kBoundary);
  EXPECT_NEAR(ElementConfidence(e), 0.48, 1e-12);
  // A boundary predicted as divider (most probable class) is a divider false positive and a
  // boundary miss.
  MapEvaluator eval;
  VectorMap pred;
  pred.elements = {Element(MapClass::kDivider, {{-25, -5.0}, {25, -5.5}}, false)};
  eval.AddFrame(pred,
                {Element(MapClass::kBoundary, {{-25, -5.0}, {25, -5.5}}, false),
                 Element(MapClass::kDivider, {{-20, 1.75}, {25, 1.75}}, false)},
                "day");
  const MapEvalReport r = eval.Report();
  EXPECT_DOUBLE_EQ(r.ap.ap[static_cast<int>(MapClass::kBoundary)], 0.0);
  EXPECT_DOUBLE_EQ(r.ap.ap[static_cast<int>(MapClass::kDivider)], 0.0);
  EXPECT_TRUE(std::isnan(r.ap.ap[static_cast<int>(MapClass::kPedCrossing)]));
  EXPECT_DOUBLE_EQ(r.ap.map, 0.0);  // mean over the classes with ground truth
}

TEST(MapEvaluator, CalibratedNoisyMapCoversAsClaimedAndMisScaledDoesNot) {
  std::mt19937_64 rng(11);
  MapEvaluator calibrated, over_confident;
  for (int f = 0; f < 150; ++f) {
    calibrated.AddFrame(NoisyPrediction(Scene(), 0.15, 0.15, rng), Scene(),
                        f % 2 ? "day" : "night");
    over_confident.AddFrame(NoisyPrediction(Scene(), 0.15, 0.05, rng), Scene(), "day");
  }
  const MapEvalReport r = calibrated.Report();
  EXPECT_EQ(r.matched_elements, 600);
  const CalibrationSummary s = r.calibration.Overall();
  ASSERT_EQ(s.count, 600 * 20 * 2);
  const double n = static_cast<double>(s.count);
  EXPECT_NEAR(s.coverage_50, 0.5, 4.0 * std::sqrt(0.25 / n) + 0.01);
  EXPECT_NEAR(s.coverage_90, 0.9, 4.0 * std::sqrt(0.09 / n) + 0.01);
  EXPECT_NEAR(s.nll, 1.0 + std::log(2 * 0.15), 0.05);
  EXPECT_GT(r.ap.map, 0.9);
  EXPECT_EQ(r.ap_by_condition.at("day").frames, 75);
  const CalibrationSummary bad = over_confident.Report().calibration.Overall();
  EXPECT_LT(bad.coverage_90, 0.6);
  EXPECT_GT(bad.nll, s.nll);
}

TEST(MapEvaluator, ShiftedElementsLowerApAtTightThresholdsOnlyAndPerCondition) {
  MapEvaluator eval;
  VectorMap exact, shifted;
  exact.elements = Scene();
  shifted.elements = Scene();
  for (auto& e : shifted.elements)
    for (auto& v : e.vertices) v.y += 0.7;
  eval.AddFrame(exact, Scene(), "day");
  eval.AddFrame(shifted, Scene(), "night");
  const MapEvalReport r = eval.Report();
  EXPECT_DOUBLE_EQ(r.ap_by_condition.at("day").map, 1.0);
  const ApSummary& night = r.ap_by_condition.at("night");
  const int div = static_cast<int>(MapClass::kDivider);
  EXPECT_DOUBLE_EQ(night.ap_by_threshold[div][0], 0.0);
  EXPECT_DOUBLE_EQ(night.ap_by_threshold[div][1], 1.0);
  EXPECT_DOUBLE_EQ(night.ap_by_threshold[div][2], 1.0);
}

TEST(MapEvaluator, ShortPredictionHasAlongLineErrorsThatTheNearestDiagnosticLeavesOut) {
  // A divider predicted on the true line but only over 17 of its 20 m: still a TP at 1.0 m
  // (Chamfer ~0.12 m); vertex k sits 3k/19 m short of its counterpart along x.
  MapEvaluator eval;
  VectorMap pred;
  pred.elements = {
      Element(MapClass::kDivider, ResampleEvenly({{0, 2}, {17, 2}}, 20, false), false, 0.9, 0.1)};
  eval.AddFrame(pred, {Element(MapClass::kDivider, {{0, 2}, {20, 2}}, false)}, "day");
  const MapEvalReport r = eval.Report();
  ASSERT_EQ(r.matched_elements, 1);
  // x: |error| = 3k/19 <= 0.1 ln 10 = 0.23 only for k <= 1.
  EXPECT_NEAR(r.calibration.Axis(0).coverage_90, 2.0 / 20.0, 1e-12);
  EXPECT_NEAR(r.calibration.Axis(1).coverage_90, 1.0, 1e-12);
  EXPECT_NEAR(r.calibration_nearest.Overall().coverage_50, 1.0, 1e-12);
  // Vertices at x = 17k/19 from 0 to 17 m, y = 2: bands by their distance from the ego.
  EXPECT_EQ(r.calibration_by_distance.at("0-10").Overall().count, 2 * 11);
  EXPECT_EQ(r.calibration_by_distance.at("10-20").Overall().count, 2 * 9);
  EXPECT_EQ(r.calibration_by_distance.count("20-30"), 0u);
}

TEST(MapEvaluator, EveryCalibratedVertexIsReportedWithItsTruthPoint) {
  // The same short divider: vertex k at x = 17k/19 against its truth point at x = 20k/19;
  // an unmatched crossing far away reports nothing.
  std::vector<CalibratedVertex> seen;
  MapEvalOptions options;
  options.on_calibrated_vertex = [&seen](const CalibratedVertex& v) { seen.push_back(v); };
  MapEvaluator eval(options);
  VectorMap pred;
  pred.stamp_ns = 42;
  pred.elements = {
      Element(MapClass::kDivider, ResampleEvenly({{0, 2}, {17, 2}}, 20, false), false, 0.9, 0.1),
      Element(MapClass::kPedCrossing, {{-20, -10}, {-18, -10}, {-18, -8}, {-20, -8}}, true)};
  const std::string night = "night";  // the report points at it
  eval.AddFrame(pred, {Element(MapClass::kDivider, {{0, 2}, {20, 2}}, false)}, night);
  ASSERT_EQ(seen.size(), 20u);
  for (size_t k = 0; k < seen.size(); ++k) {
    EXPECT_EQ(seen[k].stamp_ns, 42);
    EXPECT_EQ(seen[k].cls, MapClass::kDivider);
    EXPECT_EQ(*seen[k].condition, "night");
    EXPECT_EQ(seen[k].index, k);
    EXPECT_EQ(seen[k].count, 20u);
    EXPECT_NEAR(seen[k].truth.x(), 20.0 * k / 19.0, 1e-9);
    EXPECT_NEAR(seen[k].predicted->x, 17.0 * k / 19.0, 1e-9);
    EXPECT_DOUBLE_EQ(seen[k].predicted->b_x, 0.1);
  }
}

TEST(MapEvaluator, MeanScaleByDistanceBand) {
  MapEvaluator eval;
  VectorMap pred;
  MapElement e = Element(MapClass::kDivider, {{5, 0}, {15, 0}, {25, 0}, {35, 0}}, false);
  e.vertices[0].b_x = e.vertices[0].b_y = 0.1;
  e.vertices[1].b_x = 0.2, e.vertices[1].b_y = 0.4;  // band mean uses both axes
  e.vertices[2].b_x = e.vertices[2].b_y = 0.5;
  e.vertices[3].b_x = e.vertices[3].b_y = 9.0;  // beyond the last band: not in any band
  pred.elements = {e};
  eval.AddFrame(pred, {}, "rain");
  const nlohmann::json j = ToJson(eval.Report());
  EXPECT_NEAR(j["b_by_distance"]["0-10"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(j["b_by_distance"]["10-20"].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(j["b_by_distance"]["20-30"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["b_by_condition"]["rain"].get<double>(), (0.1 + 0.3 + 0.5 + 9.0) / 4, 1e-12);
  EXPECT_TRUE(j["mAP"].is_null());  // no ground truth at all
}

}  // namespace
}  // namespace mapunc::metrics
