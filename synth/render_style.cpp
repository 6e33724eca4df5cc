// The look of each condition (see render_style.hpp).
#include "synth/render_style.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::synth {

const char* ConditionName(Condition c) {
  switch (c) {
    case Condition::kDay:
      return "day";
    case Condition::kNight:
      return "night";
    case Condition::kRain:
      return "rain";
  }
  return "day";
}

Style StyleOf(Condition c) {
  switch (c) {
    case Condition::kNight:
      return {Vec3(28, 14, 8),
              Vec3(60, 48, 42),
              Vec3(30, 26, 24),
              cv::Scalar(14, 18, 16),
              140.0,
              0.10,
              0.0,
              7};
    case Condition::kRain:
      return {Vec3(150, 148, 145),
              Vec3(185, 183, 180),
              Vec3(172, 170, 168),
              cv::Scalar(110, 115, 112),
              75.0,
              0.55,
              0.2,
              5};
    case Condition::kDay:
    default:
      return {Vec3(225, 165, 105),
              Vec3(235, 220, 205),
              Vec3(220, 212, 204),
              cv::Scalar(120, 150, 140),
              500.0,
              0.5,
              0.5,
              3};
  }
}

double HeadlightOnGround(double x, double y) {
  if (x < 1.8) return 0.0;
  const double r = std::hypot(x - 1.8, y);
  const double ang = std::atan2(y, x - 1.8);
  const double cone = std::exp(-(ang / 0.42) * (ang / 0.42));
  const double fall = std::min(1.0, std::pow(16.0 / std::max(r, 1.0), 1.7));
  const double near = std::clamp((r - 1.0) / 4.0, 0.0, 1.0);
  return 4.5 * cone * fall * near;
}

}  // namespace mapunc::synth
