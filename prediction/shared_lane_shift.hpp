// How far a mapped lane is off sideways, as the agent's recent offsets from it say.
//
// A mislocated line is off by about the same amount along its length (a frame projected
// with the wrong pitch, a line fitted to the wrong edge), so one lateral error δ is shared
// by every recent pose of an agent following it: offset_j = δ + the driver's own wander.
// With δ ~ Laplace(0, b_map) (the map's lateral scale there) and the wander ~ Laplace(0,
// b_driver) per pose, the poses' joint density under "it follows this lane" is
//   ∫ Lap(δ; b_map) Π_j Lap(o_j - δ; b_driver) dδ.
// Counting the map's error once, rather than once per pose, is what lets a lane the mapper
// is unsure of still fit an agent that drives parallel to it.
#pragma once

#include <vector>

namespace mapunc::prediction {

struct SharedLaneShift {
  // log of the joint density above relative to its peak without map error, Π_j Lap(0;
  // b_driver): 0 for an agent exactly on a lane the map is sure of, and with b_map = 0 it
  // is -Σ_j |o_j| / b_driver.
  double log_evidence = 0.0;
  double mean_m = 0.0;  // posterior mean of δ (left of the lane > 0): where the lane lies
};

/// The shared shift of a lane from the agent's signed offsets to it (left > 0). Exact:
/// the integrand is piecewise exponential in δ between 0 and the offsets.
SharedLaneShift EstimateSharedLaneShift(const std::vector<double>& offsets_m, double b_map_m,
                                        double b_driver_m);

}  // namespace mapunc::prediction
