#include "synth/body_motion.hpp"

#include <cmath>

#include "synth/rng.hpp"

namespace mapunc::synth {

BodyMotion::BodyMotion(double pitch_sigma_rad, double roll_sigma_rad, double heave_sigma_m,
                       uint64_t seed) {
  const double sigma[3] = {pitch_sigma_rad, roll_sigma_rad, heave_sigma_m};
  Rng rng(seed, "body-motion");
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j) {
      // A sinusoid of amplitude A has variance A^2 / 2; three of them
      // (independent phases) sum to sigma^2 with A = sigma sqrt(2 / 3).
      Wave& w = waves_[k][j];
      w.amplitude = sigma[k] * std::sqrt(2.0 / 3.0);
      w.omega = 2.0 * M_PI * rng.Uniform(0.3, 2.0);
      w.phase = rng.Uniform(0.0, 2.0 * M_PI);
    }
}

BodyPose BodyMotion::At(double t_s) const {
  double v[3] = {0.0, 0.0, 0.0};
  for (int k = 0; k < 3; ++k)
    for (const Wave& w : waves_[k])
      if (w.amplitude != 0.0) v[k] += w.amplitude * std::sin(w.omega * t_s + w.phase);
  return {v[0], v[1], v[2]};
}

}  // namespace mapunc::synth
