#include "metrics/chamfer_ap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mapunc::metrics {
namespace {

std::vector<int> OrderByDescendingConfidence(const std::vector<double>& confidences) {
  std::vector<int> order(confidences.size());
  std::iota(order.begin(), order.end(), 0);
  // Stable, so equal confidences keep input order (deterministic).
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return confidences[a] > confidences[b]; });
  return order;
}

}  // namespace

SampledLine SampleForAp(const Points2& vertices, bool closed, const ChamferApOptions& options) {
  return SampledLine{ResampleEvenly(vertices, options.num_sample_points, closed)};
}

Eigen::MatrixXd ChamferScoreMatrix(const std::vector<SampledLine>& predictions,
                                   const std::vector<SampledLine>& ground_truth, double buffer_m) {
  Eigen::MatrixXd scores = Eigen::MatrixXd::Constant(
      static_cast<int>(predictions.size()), static_cast<int>(ground_truth.size()), kUnscoredPair);
  for (size_t i = 0; i < predictions.size(); ++i) {
    const Points2& p = predictions[i].points;
    for (size_t j = 0; j < ground_truth.size(); ++j) {
      const Points2& g = ground_truth[j].points;
      if (p.empty() || g.empty() || !PolylinesWithin(p, g, 2.0 * buffer_m)) continue;
      Eigen::MatrixXd d(p.size(), g.size());
      for (size_t a = 0; a < p.size(); ++a)
        for (size_t b = 0; b < g.size(); ++b) d(a, b) = (p[a] - g[b]).norm();
      const double pred_to_gt = d.rowwise().minCoeff().mean();
      const double gt_to_pred = d.colwise().minCoeff().mean();
      scores(i, j) = -(pred_to_gt + gt_to_pred) / 2.0;
    }
  }
  return scores;
}

FrameMatch MatchFrame(const Eigen::MatrixXd& scores, const std::vector<double>& confidences,
                      double threshold_m) {
  const int n_pred = static_cast<int>(confidences.size());
  FrameMatch match{std::vector<bool>(n_pred, false), std::vector<int>(n_pred, -1)};
  if (scores.cols() == 0) return match;  // no ground truth: every prediction is false
  std::vector<bool> taken(scores.cols(), false);
  for (int i : OrderByDescendingConfidence(confidences)) {
    Eigen::Index best_j = 0;
    const double best = scores.row(i).maxCoeff(&best_j);
    if (best >= -threshold_m && !taken[best_j]) {
      taken[best_j] = true;
      match.true_positive[i] = true;
      match.matched_gt[i] = static_cast<int>(best_j);
    }
  }
  return match;
}

double VocAreaAp(const std::vector<double>& recalls, const std::vector<double>& precisions) {
  std::vector<double> mrec{0.0}, mpre{0.0};
  mrec.insert(mrec.end(), recalls.begin(), recalls.end());
  mpre.insert(mpre.end(), precisions.begin(), precisions.end());
  mrec.push_back(1.0);
  mpre.push_back(0.0);
  for (size_t i = mpre.size() - 1; i > 0; --i) mpre[i - 1] = std::max(mpre[i - 1], mpre[i]);
  double ap = 0.0;
  for (size_t i = 0; i + 1 < mrec.size(); ++i)
    if (mrec[i + 1] != mrec[i]) ap += (mrec[i + 1] - mrec[i]) * mpre[i + 1];
  return ap;
}

ClassApAccumulator::ClassApAccumulator(std::vector<double> thresholds_m)
    : thresholds_m_(std::move(thresholds_m)), tp_(thresholds_m_.size()) {}

std::vector<FrameMatch> ClassApAccumulator::AddFrame(const std::vector<SampledLine>& predictions,
                                                     const std::vector<double>& confidences,
                                                     const std::vector<SampledLine>& ground_truth,
                                                     double buffer_m) {
  return AddScoredFrame(ChamferScoreMatrix(predictions, ground_truth, buffer_m), confidences);
}

std::vector<FrameMatch> ClassApAccumulator::AddScoredFrame(const Eigen::MatrixXd& scores,
                                                           const std::vector<double>& confidences) {
  num_gt_ += scores.cols();
  std::vector<FrameMatch> matches;
  for (size_t t = 0; t < thresholds_m_.size(); ++t) {
    matches.push_back(MatchFrame(scores, confidences, thresholds_m_[t]));
    for (bool tp : matches.back().true_positive) tp_[t].push_back(tp);
  }
  confidences_.insert(confidences_.end(), confidences.begin(), confidences.end());
  return matches;
}

double ClassApAccumulator::Ap(size_t t) const {
  if (num_gt_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<int> order = OrderByDescendingConfidence(confidences_);
  std::vector<double> recalls, precisions;
  recalls.reserve(order.size());
  precisions.reserve(order.size());
  double tp = 0.0, fp = 0.0;
  for (int i : order) {
    (tp_[t][i] ? tp : fp) += 1.0;
    recalls.push_back(tp / static_cast<double>(num_gt_));
    precisions.push_back(tp / (tp + fp));
  }
  return VocAreaAp(recalls, precisions);
}

double ClassApAccumulator::MeanAp() const {
  if (num_gt_ == 0 || thresholds_m_.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (size_t t = 0; t < thresholds_m_.size(); ++t) sum += Ap(t);
  return sum / static_cast<double>(thresholds_m_.size());
}

}  // namespace mapunc::metrics
