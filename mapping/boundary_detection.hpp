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

/// How far either side of a road edge its step is measured: beyond the ~1 m
/// smoothing of the outline, inside the pavement or verge.
inline constexpr double kEdgeStepSideM = 1.0;

/// The brightness step across a road edge: the median over the line's
/// vertices of |background `side_m` to its left - `side_m` to its right|,
/// where both are observed (0 when nowhere).
double EdgeStep(const std::vector<Eigen::Vector2d>& line, const cv::Mat& background,
                const cv::Mat& observed, const BevGrid& grid, double side_m);

/// The evidence of two lines joined into `joined`: spread and edge step
/// weighted by length (the edge step 0, not measured, when either was not: a
/// kerb stone is evidence enough), quality, contrast and SNR the larger.
void JoinEvidence(const RawElement& a, const RawElement& b, RawElement* joined);

/// Joins open lines whose ends face each other across at most `max_gap` m
/// (lateral offset at most `max_lateral` + 10 % of the gap, directions within
/// `max_angle_rad`): occluded or unobserved ground between them; the bridge
/// gets gap_m.
std::vector<RawElement> JoinCollinear(std::vector<RawElement> lines, double max_gap,
                                      double max_lateral, double max_angle_rad);

}  // namespace mapunc::mapping
