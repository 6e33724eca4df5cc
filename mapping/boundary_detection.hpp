// Road boundaries from the asphalt region: the outline of the region of
// asphalt brightness around the ego, cut at sharp turns; and the join of
// boundary pieces facing each other across a gap.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mapping/bev_grid.hpp"
#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {

/// Outline pieces of the asphalt region (background within `threshold` of
/// `asphalt`) around the ego, without the parts next to unseen ground or the
/// grid border.
std::vector<RawElement> FindBoundaries(const cv::Mat& background, const cv::Mat& observed,
                                       double asphalt, double threshold, const BevGrid& grid,
                                       const ExtractionOptions& o);

/// Joins open lines whose ends face each other across at most `max_gap` m
/// (lateral offset at most `max_lateral` + 10 % of the gap, directions within
/// `max_angle_rad`): occluded or unobserved ground between them; the bridge
/// gets gap_m.
std::vector<RawElement> JoinCollinear(std::vector<RawElement> lines, double max_gap,
                                      double max_lateral, double max_angle_rad);

}  // namespace mapunc::mapping
