// The time chart draws what it is given: each series in its colour, a
// shaded span where a fault was.
#include "viz/time_chart.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mapunc::viz {
namespace {

int PixelsOf(const cv::Mat& img, const cv::Scalar& bgr) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      n += p[0] == bgr[0] && p[1] == bgr[1] && p[2] == bgr[2];
    }
  return n;
}

TEST(TimeChart, DrawsEachSeriesInItsColourAndShadesTheSpans) {
  TimeChart c;
  c.title = "t";
  c.y_label = "MB";
  c.series = {{"a", {0, 10, 20}, {1, 2, 3}}, {"b", {0, 10, 20}, {3, NAN, 1}}};
  const cv::Mat without = DrawTimeChart(c);
  EXPECT_EQ(without.cols, c.width_px);
  EXPECT_EQ(without.rows, c.height_px);
  EXPECT_GT(PixelsOf(without, SeriesColour(0)), 30);  // its legend line at least
  EXPECT_GT(PixelsOf(without, SeriesColour(1)), 30);
  EXPECT_EQ(PixelsOf(without, cv::Scalar(215, 215, 245)), 0);
  c.spans = {{5, 8, "kill"}};
  EXPECT_GT(PixelsOf(DrawTimeChart(c), cv::Scalar(215, 215, 245)), 1000);
  EXPECT_NE(SeriesColour(0), SeriesColour(1));
}

}  // namespace
}  // namespace mapunc::viz
