// Non-maximum suppression of open lines of one class. The same kerb or lane
// line is often found twice (as a kerb stone and as the asphalt outline, or
// from two fragments continued to the range edge); the evaluation counts a
// second copy as a false positive, so only the best-supported copy is kept.
#pragma once

#include <vector>

#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {

/// Keeps lines in descending quality; a line is dropped when more than
/// `max_shared` of its length (sampled every metre) lies within `distance_m`
/// of a line already kept. Closed elements and other classes pass untouched.
std::vector<RawElement> SuppressDuplicateLines(std::vector<RawElement> lines, MapClass cls,
                                               double distance_m, double max_shared);

}  // namespace mapunc::mapping
