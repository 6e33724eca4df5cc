// Vectorization: a raw element becomes V evenly spaced, ordered vertices with a
// covariance and Laplace scale per vertex, class probabilities and a score.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/map_types.hpp"
#include "mapping/bev_image.hpp"
#include "mapping/element_extraction.hpp"
#include "mapping/ground_lookup.hpp"
#include "mapping/mapper_options.hpp"

namespace mapunc::mapping {

/// A map element with the full 2x2 covariance (m^2, including kappa^2) of each
/// vertex, kept internally for streaming fusion; element.vertices carry b.
struct VectorElement {
  MapElement element;
  std::vector<Eigen::Matrix2d> cov;
};

/// Class probabilities (summing to 1) of an element of class `cls` whose
/// evidence has quality q in [0, 1]: the detected class gets 0.55 + 0.4 q, the
/// rest goes to the classes it is most often confused with.
std::array<double, kNumMapClasses> ClassProbabilities(MapClass cls, double quality);

VectorElement Vectorize(const RawElement& raw, int num_vertices, const GroundLookup& lookup,
                        const BevImage& bev, const UncertaintyOptions& options);

/// Recomputes vertices' b from cov (after fusion or warping).
void UpdateScales(VectorElement* e, const UncertaintyOptions& options);

}  // namespace mapunc::mapping
