// A chart of series over time (the soak's RSS, latency and rates): time on
// x, one coloured line per series with a legend, shaded spans (faults) and
// labelled axes, drawn with OpenCV and written as PNG.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace mapunc::viz {

struct TimeSeries {
  std::string name;
  std::vector<double> t_s, value;  // same length; NaN values leave a gap
};

struct TimeSpan {
  double from_s = 0, to_s = 0;
  std::string label;  // drawn at the top of the span
};

struct TimeChart {
  std::string title, y_label;
  std::vector<TimeSeries> series;
  std::vector<TimeSpan> spans;
  int width_px = 1000, height_px = 420;
};

/// The chart as an image (axes from the data: x from 0, y from 0 or the
/// smallest value when negative).
cv::Mat DrawTimeChart(const TimeChart& chart);

/// A distinct colour (BGR) for series i.
cv::Scalar SeriesColour(size_t i);

}  // namespace mapunc::viz
