#include "metrics/chamfer_ap.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mapunc::metrics {
namespace {

const ChamferApOptions kOptions;

SampledLine Line(double x0, double y0, double x1, double y1) {
  return SampleForAp({{x0, y0}, {x1, y1}}, false, kOptions);
}

TEST(ChamferScore, IdenticalLinesScoreZeroAndLateralShiftScoresItsOffset) {
  const auto s = ChamferScoreMatrix({Line(0, 0, 20, 0), Line(0, 0.7, 20, 0.7)}, {Line(0, 0, 20, 0)},
                                    kOptions.buffer_m);
  EXPECT_NEAR(s(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(s(1, 0), -0.7, 1e-12);
}

TEST(ChamferScore, ChamferIsTheMeanOfBothDirections) {
  // Prediction 0..9.9 m (samples every 0.1 m), GT 0..19.8 m (every 0.2 m), both 100 samples.
  // pred->GT: odd samples are 0.1 m from a GT sample, even ones 0: mean 0.05 m.
  // GT->pred: GT samples at 0.2k for k >= 50 are 0.2k - 9.9 from the prediction's end:
  // sum over k = 50..99 is 250 m, mean 2.5 m. Score -(0.05 + 2.5) / 2 = -1.275.
  const auto s = ChamferScoreMatrix({Line(0, 0, 9.9, 0)}, {Line(0, 0, 19.8, 0)}, kOptions.buffer_m);
  EXPECT_NEAR(s(0, 0), -1.275, 1e-9);
}

TEST(ChamferScore, PairsFartherThanTwoBuffersAreNotScored) {
  const auto s = ChamferScoreMatrix({Line(0, 3.9, 20, 3.9), Line(0, 4.1, 20, 4.1)},
                                    {Line(0, 0, 20, 0)}, kOptions.buffer_m);
  EXPECT_NEAR(s(0, 0), -3.9, 1e-12);
  EXPECT_EQ(s(1, 0), kUnscoredPair);
}

TEST(VocAreaAp, MatchesHandComputedValues) {
  EXPECT_DOUBLE_EQ(VocAreaAp({0.5, 1.0}, {1.0, 1.0}), 1.0);
  // Sorted outcomes FP, TP, TP with 2 GT: recall 0, .5, 1; precision 0, .5, 2/3. Precision
  // made monotone is 2/3 everywhere below recall 1: AP = 2/3.
  EXPECT_NEAR(VocAreaAp({0.0, 0.5, 1.0}, {0.0, 0.5, 2.0 / 3.0}), 2.0 / 3.0, 1e-12);
  // TP, FP with 2 GT: recall .5 at precision 1, never reaches 1: AP = 0.5.
  EXPECT_NEAR(VocAreaAp({0.5, 0.5}, {1.0, 0.5}), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(VocAreaAp({}, {}), 0.0);
}

TEST(MatchFrame, GreedyByConfidenceAndTakenGroundTruthMakesFalsePositive) {
  // Two predictions both best on GT 0; GT 1 is within threshold for prediction 1 but it is not
  // its best, so (as in MapTR) it is a false positive rather than falling back.
  Eigen::MatrixXd scores(2, 2);
  scores << -0.2, -100, -0.1, -0.4;
  const FrameMatch m = MatchFrame(scores, {0.9, 0.5}, 0.5);
  EXPECT_TRUE(m.true_positive[0]);
  EXPECT_EQ(m.matched_gt[0], 0);
  EXPECT_FALSE(m.true_positive[1]);
  EXPECT_EQ(m.matched_gt[1], -1);
  // Swap confidences: prediction 1 now takes GT 0 first.
  const FrameMatch m2 = MatchFrame(scores, {0.4, 0.5}, 0.5);
  EXPECT_TRUE(m2.true_positive[1]);
  EXPECT_FALSE(m2.true_positive[0]);
}

TEST(ClassAp, PerfectPredictionHasApOneAtEveryThreshold) {
  ClassApAccumulator acc;
  for (int frame = 0; frame < 3; ++frame) {
    std::vector<SampledLine> gt{Line(0, 0, 20, 0), Line(0, 3.5, 20, 3.5), Line(-10, -5, 15, -6)};
    acc.AddFrame(gt, {0.9, 0.8, 0.7}, gt);
  }
  EXPECT_EQ(acc.NumGroundTruth(), 9);
  for (size_t t = 0; t < 3; ++t) EXPECT_DOUBLE_EQ(acc.Ap(t), 1.0);
  EXPECT_DOUBLE_EQ(acc.MeanAp(), 1.0);
}

TEST(ClassAp, ShiftOfSevenTenthsIsTruePositiveOnlyAtOneAndOneAndAHalfMetres) {
  ClassApAccumulator acc;
  acc.AddFrame({Line(0, 0.7, 20, 0.7)}, {0.9}, {Line(0, 0, 20, 0)});
  EXPECT_DOUBLE_EQ(acc.Ap(0), 0.0);
  EXPECT_DOUBLE_EQ(acc.Ap(1), 1.0);
  EXPECT_DOUBLE_EQ(acc.Ap(2), 1.0);
  EXPECT_NEAR(acc.MeanAp(), 2.0 / 3.0, 1e-12);
}

TEST(ClassAp, ConfidentFalsePositiveLowersApAsVocDictates) {
  const std::vector<SampledLine> gt{Line(0, 0, 20, 0), Line(0, 3.5, 20, 3.5)};
  const std::vector<SampledLine> preds{Line(0, 12, 20, 12), Line(0, 0, 20, 0),
                                       Line(0, 3.5, 20, 3.5)};
  ClassApAccumulator confident_fp;
  confident_fp.AddFrame(preds, {0.9, 0.8, 0.7}, gt);
  EXPECT_NEAR(confident_fp.Ap(1), 2.0 / 3.0, 1e-12);  // FP, TP, TP (hand-computed above)
  ClassApAccumulator unsure_fp;
  unsure_fp.AddFrame(preds, {0.1, 0.8, 0.7}, gt);
  EXPECT_DOUBLE_EQ(unsure_fp.Ap(1), 1.0);  // TP, TP, FP: full recall at precision 1
}

TEST(ClassAp, RankingIsAcrossFramesAndMissesLowerRecall) {
  ClassApAccumulator acc;
  // Frame 1: one GT found (conf 0.6). Frame 2: a FP at 0.9 and a missed GT.
  acc.AddFrame({Line(0, 0, 20, 0)}, {0.6}, {Line(0, 0, 20, 0)});
  acc.AddFrame({Line(0, 20, 20, 20)}, {0.9}, {Line(0, 0, 20, 0)});
  // Sorted: FP (0.9), TP (0.6): recall 0, .5; precision 0, .5 -> AP = .5 * .5 = .25.
  EXPECT_NEAR(acc.Ap(1), 0.25, 1e-12);
}

TEST(ClassAp, NoGroundTruthGivesNaNAndPredictionsWithoutGroundTruthAreFalse) {
  ClassApAccumulator empty;
  empty.AddFrame({Line(0, 0, 20, 0)}, {0.9}, {});
  EXPECT_TRUE(std::isnan(empty.Ap(0)));
  ClassApAccumulator acc;
  acc.AddFrame({Line(0, 0, 20, 0)}, {0.9}, {});                   // FP in a frame without GT
  acc.AddFrame({Line(0, 0, 20, 0)}, {0.5}, {Line(0, 0, 20, 0)});  // TP
  EXPECT_NEAR(acc.Ap(1), 0.5, 1e-12);
}

TEST(ClassAp, ClosedPolygonsAreComparedAsRings) {
  ChamferApOptions o;
  const SampledLine gt = SampleForAp({{0, 0}, {4, 0}, {4, 10}, {0, 10}}, true, o);
  // The same rectangle listed from the opposite corner, reversed: the same ring, sampled half a
  // sample spacing (28 m / 99 / 2) away from the GT samples, so no sample is farther than that.
  const SampledLine pred = SampleForAp({{4, 10}, {4, 0}, {0, 0}, {0, 10}}, true, o);
  const auto s = ChamferScoreMatrix({pred}, {gt}, o.buffer_m);
  EXPECT_GE(s(0, 0), -28.0 / 99.0 / 2.0 - 1e-9);
  // The same vertices as an open line miss the 10 m side x = 0: the GT samples there (10/28 of
  // them) are 2.5 m from the line on average, so the score is about -(10/28 * 2.5) / 2 = -0.45.
  const SampledLine open = SampleForAp({{0, 0}, {4, 0}, {4, 10}, {0, 10}}, false, o);
  EXPECT_NEAR(ChamferScoreMatrix({open}, {gt}, o.buffer_m)(0, 0), -0.45, 0.05);
}

}  // namespace
}  // namespace mapunc::metrics
