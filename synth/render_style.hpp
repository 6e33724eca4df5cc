// How each condition looks to the cameras: sky and haze colours, the colour of
// ground beyond the texture, fog distance, the light on solid faces, sensor
// noise, and the ego's headlights on the ground at night. Shared by the
// camera layers, the solids and the sensor pass of the renderer.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "synth/renderer.hpp"

namespace mapunc::synth {

using Vec3 = Eigen::Vector3d;

struct Style {
  Vec3 sky_zenith, sky_horizon, haze;
  cv::Scalar far_ground;
  double fog_m;
  double ambient, sun;
  int noise_sigma;
};

Style StyleOf(Condition c);

/// Extra light of the ego's headlights on a ground point (ego frame), 0 behind the lamps.
double HeadlightOnGround(double x, double y);

/// Rounds to an 8-bit channel value, saturating (NaN gives 0).
inline unsigned char Sat(double v) {
  if (!(v > 0.0)) return 0;  // NaN too
  if (v >= 254.5) return 255;
  return static_cast<unsigned char>(static_cast<int>(v + 0.5));
}

}  // namespace mapunc::synth
