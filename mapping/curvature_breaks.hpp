// Where a lane line goes from straight to a bend (or back). The map's
// dividers are one element per road piece and a road's pieces are straights
// and arcs, so where the curvature changes a piece ends, on every lane line of
// the road at once (the cut runs along the road's normal there).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {

struct CurvatureBreak {
  Eigen::Vector2d point{0, 0};    // on the line, where the curvature changes
  Eigen::Vector2d tangent{1, 0};  // the line's direction there (unit)
};

/// Looks for one straight/bend transition on the evidence part of `line`
/// (extrapolated ends excluded): the heading along the line is fitted by a
/// constant on one side of a break and a linear ramp (constant curvature) on
/// the other; a break is reported when that explains the heading clearly
/// better than one constant curvature throughout and the bend is at least
/// `min_curvature` (1/m).
std::vector<CurvatureBreak> FindCurvatureBreaks(const RawElement& line,
                                                double min_curvature = 1.0 / 200.0);

}  // namespace mapunc::mapping
