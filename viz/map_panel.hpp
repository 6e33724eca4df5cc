// A map as a figure panel, the same in `mapunc viz map` and in a run's figures.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/map_types.hpp"
#include "viz/bev_canvas.hpp"

namespace mapunc::viz {

/// A framed BEV panel of `elements` (figure_frame.hpp): grid, ego, scale bar, axes and legend.
/// `predicted`: vertices, filled 1-sigma ellipses and fading by confidence; otherwise plain
/// lines (a ground truth). `truth_under` (may be null) is drawn thin and grey under the
/// elements, so misses and inventions show in one panel.
cv::Mat MapPanel(const std::vector<MapElement>& elements,
                 const std::vector<MapElement>* truth_under, const BevView& view,
                 const std::string& title, bool predicted);

}  // namespace mapunc::viz
