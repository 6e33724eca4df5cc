// Kerb stones versus painted dividers. Both are thin bright lines on the BEV;
// a divider has asphalt on both sides, a kerb has asphalt on one side only
// (sidewalk, grass or verge on the other). Kerb lines are the road boundary
// where the asphalt-region outline is broken by parked cars, pedestrians and
// their smears, so they become boundaries instead of false dividers.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mapping/bev_grid.hpp"
#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {

/// Which side of a line is off the road. `background` is the BEV with markings
/// removed, `asphalt` the road brightness and `threshold` the largest
/// difference from it that is still road.
struct LineSides {
  double off_left = 0.0;   // share of observed samples left of the line that are not road
  double off_right = 0.0;  // same, right of the line
  int samples_left = 0, samples_right = 0;
};
LineSides ClassifySides(const std::vector<Eigen::Vector2d>& line, const cv::Mat& background,
                        const cv::Mat& observed, double asphalt, double threshold,
                        const BevGrid& grid);

/// Moves the dividers that are kerbs out of `dividers` and returns them as
/// boundaries, shifted by `half_width_m` towards the road (the road edge is
/// the kerb's inner edge).
std::vector<RawElement> TakeKerbs(std::vector<RawElement>* dividers, const cv::Mat& background,
                                  const cv::Mat& observed, double asphalt, double threshold,
                                  const BevGrid& grid, double half_width_m);

/// Region-outline boundaries with the parts lying along a kerb line removed
/// (the kerb line is the better evidence there); what remains is split into
/// runs of at least `min_length_m`.
std::vector<RawElement> TrimAlongKerbs(const std::vector<RawElement>& region,
                                       const std::vector<RawElement>& kerbs, double distance_m,
                                       double min_length_m);

}  // namespace mapunc::mapping
