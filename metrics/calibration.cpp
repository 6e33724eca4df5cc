#include "metrics/calibration.hpp"

#include <cmath>
#include <limits>

namespace mapunc::metrics {
namespace {

double SumL1(const Points2& a, const Points2& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).cwiseAbs().sum();
  return s;
}

Points2 Reversed(const Points2& p) { return Points2(p.rbegin(), p.rend()); }

// V points on the ring, spaced perimeter / V, starting at arc length `start`, walking forward
// (direction +1) or backward (-1).
Points2 RingSamples(const Points2& ring, double perimeter, int v, double start, int direction) {
  Points2 out;
  out.reserve(v);
  for (int k = 0; k < v; ++k)
    out.push_back(PointAtArcLength(ring, true, start + direction * perimeter * k / v));
  return out;
}

}  // namespace

Points2 CorrespondingGroundTruth(const Points2& predicted_means, bool closed,
                                 const Points2& ground_truth) {
  const int v = static_cast<int>(predicted_means.size());
  if (v == 0 || ground_truth.empty()) return {};
  if (!closed) {
    const Points2 forward = ResampleEvenly(ground_truth, v, false);
    const Points2 backward = Reversed(forward);
    return SumL1(forward, predicted_means) <= SumL1(backward, predicted_means) ? forward : backward;
  }
  const double perimeter = PolylineLength(ground_truth, true);
  if (perimeter <= 0.0) return Points2(v, ground_truth.front());
  Points2 best;
  double best_l1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < v; ++k) {
    const double s_k = ArcLengthOfNearest(ground_truth, true, predicted_means[k]);
    for (int direction : {+1, -1}) {
      const double start = s_k - direction * perimeter * k / v;
      Points2 candidate = RingSamples(ground_truth, perimeter, v, start, direction);
      const double l1 = SumL1(candidate, predicted_means);
      if (l1 < best_l1) {
        best_l1 = l1;
        best = std::move(candidate);
      }
    }
  }
  return best;
}

void LaplaceCalibration::Add(int axis, double v, double mu, double b) {
  Sums& s = axes_[axis];
  if (!(b > 0.0) || !std::isfinite(b) || !std::isfinite(v) || !std::isfinite(mu)) {
    ++s.invalid;
    return;
  }
  const double z = std::abs(v - mu) / b;
  ++s.count;
  // Compare |v - mu| with b ln 2 / b ln 10 through z, which is the same inequality.
  if (z <= std::log(2.0)) ++s.in50;
  if (z <= std::log(10.0)) ++s.in90;
  s.nll += std::log(2.0 * b) + z;
  s.z += z;
}

void LaplaceCalibration::AddVertex(const Eigen::Vector2d& truth, const MapVertex& predicted) {
  Add(0, truth.x(), predicted.x, predicted.b_x);
  Add(1, truth.y(), predicted.y, predicted.b_y);
}

void LaplaceCalibration::Merge(const LaplaceCalibration& other) {
  for (int a = 0; a < 2; ++a) {
    axes_[a].count += other.axes_[a].count;
    axes_[a].invalid += other.axes_[a].invalid;
    axes_[a].in50 += other.axes_[a].in50;
    axes_[a].in90 += other.axes_[a].in90;
    axes_[a].nll += other.axes_[a].nll;
    axes_[a].z += other.axes_[a].z;
  }
}

CalibrationSummary LaplaceCalibration::Summarize(const Sums& s) {
  CalibrationSummary out;
  out.count = s.count;
  out.invalid_scale = s.invalid;
  if (s.count == 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.coverage_50 = out.coverage_90 = out.nll = out.mean_z = nan;
    return out;
  }
  const double n = static_cast<double>(s.count);
  out.coverage_50 = s.in50 / n;
  out.coverage_90 = s.in90 / n;
  out.nll = s.nll / n;
  out.mean_z = s.z / n;
  return out;
}

CalibrationSummary LaplaceCalibration::Axis(int axis) const { return Summarize(axes_[axis]); }

CalibrationSummary LaplaceCalibration::Overall() const {
  Sums pooled = axes_[0];
  pooled.count += axes_[1].count;
  pooled.invalid += axes_[1].invalid;
  pooled.in50 += axes_[1].in50;
  pooled.in90 += axes_[1].in90;
  pooled.nll += axes_[1].nll;
  pooled.z += axes_[1].z;
  return Summarize(pooled);
}

}  // namespace mapunc::metrics
