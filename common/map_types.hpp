// The probabilistic vectorized map as the core libraries see it.
// Each vertex coordinate is Laplace(mu, b); sigma = sqrt(2) * b.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry.hpp"

namespace mapunc {

/// Map element classes, in the contract's order.
enum class MapClass : int { kDivider = 0, kPedCrossing = 1, kBoundary = 2, kCenterline = 3 };
constexpr int kNumMapClasses = 4;
inline const char* const kMapClassNames[kNumMapClasses] = {"divider", "ped_crossing", "boundary",
                                                           "centerline"};

/// One vertex: location mu = (x, y) in metres and Laplace scale b per axis, in
/// the frame of the map that holds it.
struct MapVertex {
  double x = 0.0;
  double y = 0.0;
  double b_x = 0.0;
  double b_y = 0.0;
};

struct MapElement {
  uint32_t id = 0;
  std::array<double, kNumMapClasses> class_probs{};  // sums to 1
  double score = 0.0;                                // detection confidence in [0, 1]
  bool closed = false;                               // closed polygon (crossings)
  std::vector<MapVertex> vertices;

  /// The most probable class.
  MapClass Label() const {
    int best = 0;
    for (int c = 1; c < kNumMapClasses; ++c)
      if (class_probs[c] > class_probs[best]) best = c;
    return static_cast<MapClass>(best);
  }
};

/// A map in the ego frame of `ego_pose` (x forward, y left), as published.
struct VectorMap {
  int64_t stamp_ns = 0;
  std::vector<int64_t> input_stamps_ns;  // stamps of the camera images used
  Pose2 ego_pose;                        // ego pose in the global frame at stamp_ns
  double range_x_m = 60.0;               // longitudinal extent, centred on the ego
  double range_y_m = 30.0;               // lateral extent, centred on the ego
  std::string producer;
  std::vector<MapElement> elements;
};

}  // namespace mapunc
