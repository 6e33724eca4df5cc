// Calibration of per-vertex Laplace uncertainty (beyond the paper; its stated future work).
// For a well-calibrated Laplace(mu, b), z = |v - mu| / b is Exp(1): the central 50 % interval is
// |v - mu| <= b ln 2 and the central 90 % interval is |v - mu| <= b ln 10; the NLL of one
// coordinate is log(2b) + |v - mu| / b (mean 1 + log 2b when calibrated).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "common/map_types.hpp"
#include "metrics/polyline_ops.hpp"

namespace mapunc::metrics {

/// The ground-truth point that corresponds to each predicted vertex. The ground truth is
/// resampled to as many points as the prediction has vertices, evenly by arc length and in the
/// direction (and, for closed polygons, with the starting point) that gives the least summed L1
/// distance to the predicted means:
///  - open lines: V points from one end to the other, both directions tried;
///  - closed polygons: V points spaced perimeter / V (no repeated vertex), both directions, with
///    the start chosen among the V alignments that put predicted vertex k at its own projection
///    onto the ring (a continuous refinement of "all cyclic shifts").
Points2 CorrespondingGroundTruth(const Points2& predicted_means, bool closed,
                                 const Points2& ground_truth);

/// Coverage and NLL over vertex coordinates, per axis (0 = x, 1 = y) and pooled.
struct CalibrationSummary {
  int64_t count = 0;          // coordinates scored
  int64_t invalid_scale = 0;  // coordinates skipped for b <= 0 or not finite
  double coverage_50 = 0.0;   // share with |v - mu| <= b ln 2
  double coverage_90 = 0.0;   // share with |v - mu| <= b ln 10
  double nll = 0.0;           // mean log(2b) + |v - mu| / b
  double mean_z = 0.0;        // mean |v - mu| / b (1 when calibrated)
};

class LaplaceCalibration {
 public:
  /// One coordinate: truth v, location mu, scale b, on `axis`.
  void Add(int axis, double v, double mu, double b);
  /// One vertex: truth (x, y) against a predicted vertex.
  void AddVertex(const Eigen::Vector2d& truth, const MapVertex& predicted);
  void Merge(const LaplaceCalibration& other);

  CalibrationSummary Axis(int axis) const;
  CalibrationSummary Overall() const;

 private:
  struct Sums {
    int64_t count = 0, invalid = 0, in50 = 0, in90 = 0;
    double nll = 0.0, z = 0.0;
  };
  static CalibrationSummary Summarize(const Sums& s);
  std::array<Sums, 2> axes_{};
};

}  // namespace mapunc::metrics
