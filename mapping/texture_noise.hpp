// How rough the ground is around a line. The marking threshold and a line's SNR use
// one noise level for the whole BEV, which even asphalt sets; gravel, grass, cobbles,
// sunlit concrete and smeared facades are full of bright specks, and chains of them
// passed as dividers on the real frames (wiggling through a verge, across a car park).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "mapping/bev_grid.hpp"

namespace mapunc::mapping {

/// Per cell (CV_32F): the mean top-hat of the observed cells that are neither markings
/// (top-hat >= `threshold`) nor within two cells of one, in a square of `window_cells`,
/// over that mean across the whole BEV.
/// About 1 on even ground; 0 where the window saw nothing.
cv::Mat TextureNoise(const cv::Mat& tophat, const cv::Mat& observed, double threshold,
                     double window_cells);

/// Mean of a CV_32F field at the cells of the line's points (points outside the grid
/// skipped; 1 when none is inside).
double MeanAlong(const cv::Mat& field, const std::vector<Eigen::Vector2d>& line,
                 const BevGrid& grid);

}  // namespace mapunc::mapping
