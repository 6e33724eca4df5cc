// A BEV panel made readable as a figure: a title above it, x (forward) and y (left) tick labels
// in metres with the axis names, a scale bar on the map, and a legend to the right, outside
// the map so it never hides an element.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "viz/bev_canvas.hpp"

namespace mapunc::viz {

struct LegendEntry {
  enum class Mark { kLine, kDashed, kBox, kEllipse, kCross };
  std::string label;
  cv::Scalar colour;
  Mark mark = Mark::kLine;
};

/// The map classes in their colours (divider, ped_crossing, boundary, centerline).
std::vector<LegendEntry> MapClassLegend();

/// A bar of `length_m` with its length written above it, at the bottom-right of the map.
void DrawScaleBar(BevCanvas& canvas, double length_m = 10.0);

/// The canvas inside a white frame: `title` above (it may hold several lines separated by
/// '\n'), ticks every `tick_m` metres on the left (x forward) and bottom (y left) with labels,
/// and `legend` to the right of the map.
cv::Mat FramePanel(const BevCanvas& canvas, const std::string& title,
                   const std::vector<LegendEntry>& legend, double tick_m = 10.0);

}  // namespace mapunc::viz
