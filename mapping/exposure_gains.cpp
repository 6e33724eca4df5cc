#include "mapping/exposure_gains.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace mapunc::mapping {
namespace {

// Overlap samples of one camera pair: a brightness histogram per camera.
struct PairHistograms {
  std::array<int, 256> a{};
  std::array<int, 256> b{};
  int n = 0;
};

double HistogramMedian(const std::array<int, 256>& h, int n) {
  int acc = 0;
  for (int v = 0; v < 256; ++v) {
    acc += h[v];
    if (2 * acc >= n) return v + 0.5;
  }
  return 255.5;
}

}  // namespace

ExposureGains EstimateExposureGains(const GroundLookup& lookup, const std::vector<cv::Mat>& images,
                                    double tolerance, double max_gain) {
  const int n = static_cast<int>(images.size());
  ExposureGains out;
  out.gain.assign(n, 1.0);
  if (n < 2) return out;
  // Every cell: the overlaps near the rig are thin wedges (on the nuScenes rig 1-5 % of
  // the cells within 12 m have a second view), and sampling every third cell in each
  // direction left each pair 6-46 cells, below the minimum, so no gain was ever estimated.
  constexpr int kStride = 1;
  // Nearly black or saturated pixels carry no exposure ratio.
  constexpr int kDark = 8, kBright = 250;
  // A pair needs this many shared cells to be trusted.
  constexpr int kMinSamples = 100;
  // Only ground near the rig: farther out the overlaps hold mostly what
  // stands beside the road (facades, parked cars), smeared differently by
  // each camera, so their medians compare different things.
  constexpr float kMaxRangeM = 12.0f;
  const BevGrid& grid = lookup.grid();
  std::map<std::pair<int, int>, PairHistograms> pairs;
  for (int r = 0; r < grid.rows; r += kStride) {
    for (int c = 0; c < grid.cols; c += kStride) {
      const CellGeometry& cell = lookup.Cell(r, c);
      if (cell.second.weight <= 0.0f || cell.range_m > kMaxRangeM) continue;
      int ca = cell.best.camera, cb = cell.second.camera;
      if (ca < 0 || cb < 0 || ca >= n || cb >= n || ca == cb) continue;
      if (images[ca].empty() || images[cb].empty()) continue;
      int pa = cell.best.pixel, pb = cell.second.pixel;
      if (ca > cb) std::swap(ca, cb), std::swap(pa, pb);
      const int va = images[ca].data[pa], vb = images[cb].data[pb];
      if (va < kDark || vb < kDark || va > kBright || vb > kBright) continue;
      PairHistograms& h = pairs[{ca, cb}];
      ++h.a[va], ++h.b[vb], ++h.n;
    }
  }
  // Least squares in log gain: one row per pair (weighted by sqrt of its
  // samples), one row fixing the mean log gain of the cameras involved at 0.
  std::vector<std::array<double, 4>> rows;  // a, b, rhs, weight
  std::vector<char> involved(n, 0);
  for (const auto& [key, h] : pairs) {
    if (h.n < kMinSamples) continue;
    const double ma = HistogramMedian(h.a, h.n), mb = HistogramMedian(h.b, h.n);
    rows.push_back({static_cast<double>(key.first), static_cast<double>(key.second),
                    std::log(mb / ma), std::sqrt(static_cast<double>(h.n))});
    involved[key.first] = involved[key.second] = 1;
  }
  out.pairs_used = static_cast<int>(rows.size());
  if (rows.empty()) return out;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<int>(rows.size()) + 1, n);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(static_cast<int>(rows.size()) + 1);
  double wsum = 0.0;
  for (size_t k = 0; k < rows.size(); ++k) {
    const auto& [a, b, rhs, w] = rows[k];
    A(static_cast<int>(k), static_cast<int>(a)) = w;
    A(static_cast<int>(k), static_cast<int>(b)) = -w;
    y(static_cast<int>(k)) = w * rhs;
    wsum += w;
  }
  for (int i = 0; i < n; ++i)
    if (involved[i]) A(static_cast<int>(rows.size()), i) = wsum;
  // Cameras without overlap evidence keep gain 1: a tiny ridge pins them.
  Eigen::MatrixXd AtA = A.transpose() * A;
  for (int i = 0; i < n; ++i)
    if (!involved[i]) AtA(i, i) += 1.0;
  const Eigen::VectorXd log_g = AtA.ldlt().solve(A.transpose() * y);
  bool any = false;
  for (int i = 0; i < n; ++i) {
    const double g = std::clamp(std::exp(log_g(i)), 1.0 / max_gain, max_gain);
    out.gain[i] = involved[i] ? g : 1.0;
    any |= std::abs(out.gain[i] - 1.0) > tolerance;
  }
  if (!any) std::fill(out.gain.begin(), out.gain.end(), 1.0);
  return out;
}

}  // namespace mapunc::mapping
