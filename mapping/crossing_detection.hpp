// Zebra crossings: three or more parallel pieces of stripe width side by
// side at a zebra's pitch become one closed polygon.
#pragma once

#include <vector>

#include "mapping/bev_grid.hpp"
#include "mapping/element_extraction.hpp"
#include "mapping/marking_pieces.hpp"

namespace mapunc::mapping {

/// Finds the crossings among `pieces` and marks their stripes `in_crossing`.
/// `noise` is the top-hat's robust noise level (for the SNR).
std::vector<RawElement> FindCrossings(std::vector<Piece>& pieces, const BevGrid& grid,
                                      const ExtractionOptions& o, double noise);

/// A crossing found in the frame of axes `a` and `b` about `origin`: the
/// rectangle [a_lo, a_hi] x [b_lo, b_hi] as a closed polygon, scored by its
/// count of stripes (or rungs) and their mean `contrast` over the top-hat's
/// `noise`.
RawElement CrossingElement(const Eigen::Vector2d& origin, const Eigen::Vector2d& a, double a_lo,
                           double a_hi, const Eigen::Vector2d& b, double b_lo, double b_hi,
                           int stripes, double contrast, double noise, double spread_m);

/// Median of `background` over the cells inside a closed element's polygon
/// (-1 when it covers no cell).
double MedianInside(const RawElement& polygon, const cv::Mat& background, const BevGrid& grid);

}  // namespace mapunc::mapping
