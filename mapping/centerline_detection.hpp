// Centerlines (optional): midway between neighbouring roughly parallel lines.
#pragma once

#include <vector>

#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {

/// Midlines of pairs of lines 2.5-5 m apart over at least 8 of their points.
std::vector<RawElement> FindCenterlines(const std::vector<RawElement>& lines);

}  // namespace mapunc::mapping
