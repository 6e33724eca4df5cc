// Chamfer-distance average precision of vectorized map elements, following the
// MapTR evaluation protocol (see docs/evaluation.md for every choice):
//  - prediction and ground truth are resampled to 100 points evenly spaced by arc length;
//  - a pair is scored only when the two lines buffered by 2 m intersect, approximated as their
//    smallest distance being <= 4 m; otherwise the score is -100;
//  - score = -(mean nearest distance pred->GT + mean nearest distance GT->pred) / 2;
//  - per frame, predictions in descending confidence are true positives when their best score
//    is >= -threshold and that ground truth is not taken yet (VOC greedy matching);
//  - per class, all frames' predictions sorted by confidence give precision/recall and the VOC
//    "area" AP.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "metrics/polyline_ops.hpp"

namespace mapunc::metrics {

struct ChamferApOptions {
  int num_sample_points = 100;
  double buffer_m = 2.0;  // each line is buffered by this much; pairs farther than 2x are skipped
  std::vector<double> thresholds_m{0.5, 1.0, 1.5};
};

constexpr double kUnscoredPair = -100.0;

/// A line ready for scoring: resampled with ResampleEvenly(num_sample_points).
struct SampledLine {
  Points2 points;
};

SampledLine SampleForAp(const Points2& vertices, bool closed, const ChamferApOptions& options);

/// scores(i, j) = chamfer score of prediction i against ground truth j (or kUnscoredPair).
Eigen::MatrixXd ChamferScoreMatrix(const std::vector<SampledLine>& predictions,
                                   const std::vector<SampledLine>& ground_truth, double buffer_m);

/// The outcome of greedy matching in one frame for one threshold.
struct FrameMatch {
  std::vector<bool> true_positive;  // per prediction (input order)
  std::vector<int> matched_gt;      // per prediction: ground-truth index, or -1
};

/// VOC greedy matching: predictions by descending confidence; each takes its best-scoring
/// ground truth if the score is >= -threshold_m and that ground truth is free, else it is a
/// false positive (it does not fall back to its second best, as in MapTR/mmdet).
FrameMatch MatchFrame(const Eigen::MatrixXd& scores, const std::vector<double>& confidences,
                      double threshold_m);

/// VOC "area" AP: recall padded with 0 and 1, precision with 0 and 0, precision made
/// monotonically non-increasing from the right, sum of recall steps times precision.
double VocAreaAp(const std::vector<double>& recalls, const std::vector<double>& precisions);

/// Accumulates one class over frames, for every threshold of the options.
class ClassApAccumulator {
 public:
  explicit ClassApAccumulator(std::vector<double> thresholds_m = {0.5, 1.0, 1.5});

  /// Adds one frame's predictions (with confidences) and ground truth of this class; returns the
  /// per-threshold matches so callers can reuse them (e.g. for calibration).
  std::vector<FrameMatch> AddFrame(const std::vector<SampledLine>& predictions,
                                   const std::vector<double>& confidences,
                                   const std::vector<SampledLine>& ground_truth,
                                   double buffer_m = 2.0);

  /// The same from a precomputed ChamferScoreMatrix (rows: predictions, cols: ground truth).
  std::vector<FrameMatch> AddScoredFrame(const Eigen::MatrixXd& scores,
                                         const std::vector<double>& confidences);

  int64_t NumGroundTruth() const { return num_gt_; }
  int64_t NumPredictions() const { return static_cast<int64_t>(confidences_.size()); }
  const std::vector<double>& Thresholds() const { return thresholds_m_; }
  /// AP at thresholds_m[t]; NaN when no ground truth was seen.
  double Ap(size_t t) const;
  /// Mean of Ap over the thresholds; NaN when no ground truth was seen.
  double MeanAp() const;

 private:
  std::vector<double> thresholds_m_;
  int64_t num_gt_ = 0;
  std::vector<double> confidences_;
  std::vector<std::vector<bool>> tp_;  // [threshold][entry]
};

}  // namespace mapunc::metrics
