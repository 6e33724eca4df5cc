#include "mapping/curvature_breaks.hpp"

#include <cmath>
#include <limits>

namespace mapunc::mapping {
namespace {

constexpr double kStepM = 1.0;       // resampling step along the line
constexpr int kHalfChord = 3;        // heading from the chord over +-3 steps
constexpr int kMinSide = 5;          // headings on each side of a break, at least
constexpr double kNoiseRad2 = 4e-4;  // mean squared heading improvement to call it a break

// Least-squares line fit y = a + b x over [i0, i1): squared error, slope.
double FitLinear(const std::vector<double>& y, int i0, int i1, double* slope) {
  const int n = i1 - i0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = i0; i < i1; ++i) sx += i, sy += y[i], sxx += double(i) * i, sxy += i * y[i];
  const double den = n * sxx - sx * sx;
  const double b = std::abs(den) > 1e-12 ? (n * sxy - sx * sy) / den : 0.0;
  const double a = (sy - b * sx) / n;
  double sse = 0;
  for (int i = i0; i < i1; ++i) sse += (y[i] - a - b * i) * (y[i] - a - b * i);
  if (slope) *slope = b;
  return sse;
}

double FitConstant(const std::vector<double>& y, int i0, int i1) {
  double m = 0;
  for (int i = i0; i < i1; ++i) m += y[i];
  m /= (i1 - i0);
  double sse = 0;
  for (int i = i0; i < i1; ++i) sse += (y[i] - m) * (y[i] - m);
  return sse;
}

}  // namespace

std::vector<CurvatureBreak> FindCurvatureBreaks(const RawElement& line, double min_curvature) {
  std::vector<CurvatureBreak> out;
  if (line.closed || line.line.size() < 2) return out;
  // The evidence part, resampled every kStepM.
  std::vector<double> cum(line.line.size(), 0.0);
  for (size_t i = 1; i < line.line.size(); ++i)
    cum[i] = cum[i - 1] + (line.line[i] - line.line[i - 1]).norm();
  const double s0 = line.extrap_start_m, s1 = cum.back() - line.extrap_end_m;
  std::vector<Eigen::Vector2d> p;
  size_t k = 1;
  for (double s = s0; s <= s1; s += kStepM) {
    while (k + 1 < cum.size() && cum[k] < s) ++k;
    const double l = cum[k] - cum[k - 1];
    const double f = l > 0 ? (s - cum[k - 1]) / l : 0.0;
    p.push_back(line.line[k - 1] + f * (line.line[k] - line.line[k - 1]));
  }
  const int n = static_cast<int>(p.size()) - 2 * kHalfChord;
  if (n < 2 * kMinSide + 2) return out;
  std::vector<double> heading(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d = p[i + 2 * kHalfChord] - p[i];
    heading[i] = std::atan2(d.y(), d.x());
    if (i > 0) {  // unwrap
      while (heading[i] - heading[i - 1] > M_PI) heading[i] -= 2 * M_PI;
      while (heading[i] - heading[i - 1] < -M_PI) heading[i] += 2 * M_PI;
    }
  }
  const double sse_one = FitLinear(heading, 0, n, nullptr);
  double best = std::numeric_limits<double>::infinity(), best_slope = 0.0;
  int best_m = -1;
  for (int m = kMinSide; m + kMinSide <= n; ++m) {
    double slope_r = 0, slope_l = 0;
    // Straight then bend, and bend then straight.
    const double a = FitConstant(heading, 0, m) + FitLinear(heading, m, n, &slope_r);
    const double b = FitLinear(heading, 0, m, &slope_l) + FitConstant(heading, m, n);
    if (a < best) best = a, best_m = m, best_slope = slope_r;
    if (b < best) best = b, best_m = m, best_slope = slope_l;
  }
  if (best_m < 0) return out;
  const double curvature = std::abs(best_slope) / kStepM;
  if (curvature < min_curvature) return out;
  if ((sse_one - best) / n < kNoiseRad2 || best > 0.5 * sse_one) return out;
  // heading[i] is the direction at p[i + kHalfChord].
  const int at = best_m + kHalfChord;
  CurvatureBreak br;
  br.point = p[at];
  br.tangent = Eigen::Vector2d(std::cos(heading[best_m]), std::sin(heading[best_m]));
  out.push_back(br);
  return out;
}

}  // namespace mapunc::mapping
