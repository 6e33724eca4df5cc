// How a vertex's Laplace spread changes when the map moves into another frame.
//
// A vertex coordinate j is Laplace(mu_j, b_j) in the frame the mapper used (the
// ego frame of the map). Its covariance there is Sigma = diag(2 b_x^2, 2 b_y^2).
// Rotating the map by R (mapper frame -> target frame) gives R Sigma R^T; the
// per-axis standard deviations sigma' are the square roots of its diagonal
// (DESIGN.md):
//   sigma_x'^2 = sigma_x^2 cos^2(t) + sigma_y^2 sin^2(t)
//   sigma_y'^2 = sigma_x^2 sin^2(t) + sigma_y^2 cos^2(t)
// The angle t is the rotation from the mapper's frame to the target frame,
// i.e. (yaw of the mapper frame) - (yaw of the target frame), both measured in
// a common parent frame. The full 2x2 covariance is kept so later steps (normal
// distances to a boundary, fused centerlines) use the correlation too.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace mapunc::prediction {

/// Symmetric 2x2 covariance, stored as its three distinct entries.
struct Cov2 {
  double xx = 0.0, xy = 0.0, yy = 0.0;

  static Cov2 FromLaplaceScales(double b_x, double b_y) {
    return {2.0 * b_x * b_x, 0.0, 2.0 * b_y * b_y};
  }
  /// R Sigma R^T for the rotation by angle `theta` (counter-clockwise).
  Cov2 Rotated(double theta) const { return RotatedCS(std::cos(theta), std::sin(theta)); }
  /// The same with the rotation given by c = cos(theta), s = sin(theta).
  Cov2 RotatedCS(double c, double s) const {
    // R = [c -s; s c]
    const double a = c * xx - s * xy, b = c * xy - s * yy;  // first row of R Sigma
    const double d = s * xx + c * xy, e = s * xy + c * yy;  // second row of R Sigma
    return {a * c - b * s, a * s + b * c, d * s + e * c};
  }
  Cov2 Scaled(double k) const { return {xx * k, xy * k, yy * k}; }
  Cov2 operator+(const Cov2& o) const { return {xx + o.xx, xy + o.xy, yy + o.yy}; }
  /// Variance along unit direction n: n^T Sigma n.
  double Along(double nx, double ny) const {
    return nx * nx * xx + 2.0 * nx * ny * xy + ny * ny * yy;
  }
  double SigmaX() const { return std::sqrt(std::max(0.0, xx)); }
  double SigmaY() const { return std::sqrt(std::max(0.0, yy)); }
};

/// sigma' of a vertex with Laplace scales (b_x, b_y) in the mapper frame, after
/// rotating by `theta` (mapper frame -> target frame): the diagonal of R Sigma R^T.
inline Eigen::Vector2d TransformedSigma(double b_x, double b_y, double theta) {
  const Cov2 c = Cov2::FromLaplaceScales(b_x, b_y).Rotated(theta);
  return {c.SigmaX(), c.SigmaY()};
}

/// The Laplace scale whose standard deviation is `sigma` (b = sigma / sqrt 2).
inline double LaplaceScaleOfSigma(double sigma) { return sigma / std::sqrt(2.0); }

/// P(X <= x) for X ~ Laplace(0, b); b must be > 0.
inline double LaplaceCdf(double x, double b) {
  return x < 0.0 ? 0.5 * std::exp(x / b) : 1.0 - 0.5 * std::exp(-x / b);
}

}  // namespace mapunc::prediction
