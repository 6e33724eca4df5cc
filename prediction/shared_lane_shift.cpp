#include "prediction/shared_lane_shift.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::prediction {
namespace {

// Below this map scale the prior on δ is a point mass at 0 to double precision.
constexpr double kPointMassB = 1e-6;

// ∫ exp(e0 + k x) dx over [0, len] as its log, and the mean of x under it (a truncated
// exponential). Written so that neither overflows for a steep k of either sign.
void IntervalMass(double e0, double k, double len, double* log_mass, double* mean) {
  const double kl = k * len;
  if (std::abs(kl) < 1e-9) {
    *log_mass = e0 + std::log(len);
    *mean = 0.5 * len;
    return;
  }
  *log_mass =
      k > 0.0 ? e0 + kl + std::log(-std::expm1(-kl) / k) : e0 + std::log(std::expm1(kl) / k);
  *mean = len / -std::expm1(-kl) - 1.0 / k;
}

}  // namespace

SharedLaneShift EstimateSharedLaneShift(const std::vector<double>& offsets_m, double b_map_m,
                                        double b_driver_m) {
  SharedLaneShift out;
  const double inv_d = 1.0 / b_driver_m;
  // Exponent of the integrand: -|δ| / b_map - Σ_j |o_j - δ| / b_driver.
  if (b_map_m < kPointMassB) {
    for (double o : offsets_m) out.log_evidence -= std::abs(o) * inv_d;
    return out;
  }
  const double inv_m = 1.0 / b_map_m;
  auto exponent = [&](double x) {
    double e = -std::abs(x) * inv_m;
    for (double o : offsets_m) e -= std::abs(o - x) * inv_d;
    return e;
  };
  std::vector<double> knots(offsets_m);
  knots.push_back(0.0);
  std::sort(knots.begin(), knots.end());
  const double outer_slope = inv_m + inv_d * static_cast<double>(offsets_m.size());
  // Pieces: the left tail, the intervals between knots, the right tail.
  std::vector<double> log_mass, mean;
  log_mass.push_back(exponent(knots.front()) - std::log(outer_slope));
  mean.push_back(knots.front() - 1.0 / outer_slope);
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    const double len = knots[i + 1] - knots[i];
    if (len <= 0.0) continue;
    const double e0 = exponent(knots[i]);
    const double slope = (exponent(knots[i + 1]) - e0) / len;
    double lm = 0.0, mu = 0.0;
    IntervalMass(e0, slope, len, &lm, &mu);
    log_mass.push_back(lm);
    mean.push_back(knots[i] + mu);
  }
  log_mass.push_back(exponent(knots.back()) - std::log(outer_slope));
  mean.push_back(knots.back() + 1.0 / outer_slope);
  const double top = *std::max_element(log_mass.begin(), log_mass.end());
  double total = 0.0, weighted = 0.0;
  for (size_t i = 0; i < log_mass.size(); ++i) {
    const double w = std::exp(log_mass[i] - top);
    total += w;
    weighted += w * mean[i];
  }
  // The prior's normalisation 1 / (2 b_map); the wander's cancels against the reference.
  out.log_evidence = top + std::log(total) - std::log(2.0 * b_map_m);
  out.mean_m = weighted / total;
  return out;
}

}  // namespace mapunc::prediction
