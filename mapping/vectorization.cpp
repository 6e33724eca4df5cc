#include "mapping/vectorization.hpp"

#include <algorithm>
#include <cmath>

#include "mapping/crossing_cuts.hpp"
#include "mapping/uncertainty_model.hpp"

namespace mapunc::mapping {

std::array<double, kNumMapClasses> ClassProbabilities(MapClass cls, double quality) {
  // Confusion shares of the remainder, per detected class (divider,
  // ped_crossing, boundary, centerline order).
  static const double kShare[kNumMapClasses][kNumMapClasses] = {
      {0.0, 0.2, 0.5, 0.3},
      {0.4, 0.0, 0.4, 0.2},
      {0.5, 0.2, 0.0, 0.3},
      {0.5, 0.2, 0.3, 0.0},
  };
  const int k = static_cast<int>(cls);
  const double main = 0.55 + 0.4 * std::clamp(quality, 0.0, 1.0);
  std::array<double, kNumMapClasses> p{};
  for (int c = 0; c < kNumMapClasses; ++c) p[c] = c == k ? main : (1.0 - main) * kShare[k][c];
  return p;
}

void UpdateScales(VectorElement* e, const UncertaintyOptions& o) {
  for (size_t i = 0; i < e->element.vertices.size(); ++i) {
    const Eigen::Vector2d b = ScaleFromCovariance(e->cov[i], o);  // cov is calibrated
    e->element.vertices[i].b_x = b.x();
    e->element.vertices[i].b_y = b.y();
  }
}

VectorElement Vectorize(const RawElement& raw, int num_vertices, const GroundLookup& lookup,
                        const BevImage& bev, const UncertaintyOptions& o) {
  VectorElement out;
  MapElement& e = out.element;
  e.closed = raw.closed;
  e.class_probs = ClassProbabilities(raw.cls, raw.quality);
  // The score says how strong the evidence is, nothing more: an element with
  // no evidence to speak of scores near 0, not at a floor.
  e.score = std::clamp(raw.quality, 0.0, 1.0);
  std::vector<double> cum;
  const std::vector<Eigen::Vector2d> pts = ResampleEvenly(raw.line, raw.closed, num_vertices, &cum);
  const double total = cum.empty() ? 0.0 : cum.back();
  const int n = static_cast<int>(pts.size());
  const double step = raw.closed ? total / std::max(1, n) : total / std::max(1, n - 1);
  const Eigen::Vector2d long_axis = raw.closed ? AxesOf(raw).u : Eigen::Vector2d(1, 0);
  std::vector<double> gaps = raw.gap_m;
  if (raw.closed && !gaps.empty()) gaps.push_back(gaps.front());
  for (int i = 0; i < n; ++i) {
    VertexContext v;
    v.position = pts[i];
    v.long_axis = long_axis;
    const int a = raw.closed ? (i - 1 + n) % n : std::max(0, i - 1);
    const int b = raw.closed ? (i + 1) % n : std::min(n - 1, i + 1);
    Eigen::Vector2d d = pts[b] - pts[a];
    v.tangent = d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
    v.t = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
    // Gap at this arc position, interpolated between the raw points.
    const double s = std::min(total, i * step);
    size_t k = std::upper_bound(cum.begin(), cum.end(), s) - cum.begin();
    k = std::clamp<size_t>(k, 1, std::max<size_t>(1, cum.size() - 1));
    if (gaps.size() >= 2 && k < gaps.size()) {
      const double l = cum[k] - cum[k - 1];
      const double f = l > 0 ? (s - cum[k - 1]) / l : 0.0;
      v.gap_m = gaps[k - 1] + f * (gaps[k] - gaps[k - 1]);
    } else if (!gaps.empty()) {
      v.gap_m = gaps.front();
    }
    v.extrapolated =
        !raw.closed && (s < raw.extrap_start_m - 1e-6 || s > total - raw.extrap_end_m + 1e-6);
    // Calibration: the along-line part of the error (where ends fall) and the
    // across-line part (where the line lies) have their own factors; they
    // scale what the evidence measured, not what missing evidence adds.
    const Eigen::Matrix2d scale = CalibrationScale(raw, v.tangent, o);
    const Eigen::Matrix2d cov =
        CalibratedCovariance(VertexCovarianceSplit(lookup, bev, raw, v, o), scale);
    out.cov.push_back(cov);
    MapVertex mv;
    mv.x = v.position.x();
    mv.y = v.position.y();
    e.vertices.push_back(mv);
  }
  UpdateScales(&out, o);
  return out;
}

}  // namespace mapunc::mapping
