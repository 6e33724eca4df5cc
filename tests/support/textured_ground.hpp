// Ground with texture in every camera, for tests that register or compare
// BEVs: zebra stripes ahead and behind, lane lines, and patches scattered
// around the ego.
#pragma once

#include "mapping/ground_renderer.hpp"

namespace mapunc::testing {

inline mapping::GroundScene TexturedGround() {
  using mapping::Stripe;
  mapping::GroundScene s;
  for (int k = -6; k <= 6; ++k) {
    s.polygons.push_back(Stripe({14.0, 1.2 * k}, {1, 0}, 3.0, 0.5, 220));
    s.polygons.push_back(Stripe({-13.0, 1.2 * k}, {1, 0}, 3.0, 0.5, 220));
  }
  for (double y : {-5.25, -1.75, 1.75, 5.25})
    for (double x = -28.0; x < 28.0; x += 9.0)
      s.polygons.push_back(Stripe({x, y}, {1, 0}, 3.0, 0.15, 230));
  for (int k = 0; k < 40; ++k) {
    const double x = -25.0 + 1.27 * k, y = (k % 2 ? 1.0 : -1.0) * (7.0 + (k * 37 % 50) * 0.1);
    s.polygons.push_back(Stripe({x, y}, {0.6, 0.8}, 0.8, 0.5, static_cast<uint8_t>(100 + k * 3)));
  }
  return s;
}

}  // namespace mapunc::testing
