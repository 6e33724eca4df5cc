#include "viz/figure_frame.hpp"

#include <gtest/gtest.h>

namespace mapunc::viz {
namespace {

const cv::Vec3b kWhite(255, 255, 255);

TEST(FramePanel, KeepsTheMapIntactAndPutsTheLegendBesideIt) {
  BevCanvas canvas(BevView{60.0, 30.0, 10.0});
  canvas.image().setTo(cv::Scalar(0, 0, 255));  // a map full of red
  const cv::Mat out = FramePanel(canvas, "title\nsecond line", MapClassLegend());
  ASSERT_GT(out.cols, canvas.image().cols + 100);  // room for the legend
  ASSERT_GT(out.rows, canvas.image().rows);
  // Find the map: red pixels form exactly the canvas, unchanged.
  int red = 0, min_u = out.cols, min_v = out.rows;
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u)
      if (out.at<cv::Vec3b>(v, u) == cv::Vec3b(0, 0, 255)) {
        ++red;
        min_u = std::min(min_u, u);
        min_v = std::min(min_v, v);
      }
  EXPECT_EQ(red, canvas.image().rows * canvas.image().cols);
  // Ink to the right of the map (the legend) and left of it (the x tick labels).
  auto ink = [&](int u0, int u1) {
    int n = 0;
    for (int v = 0; v < out.rows; ++v)
      for (int u = u0; u < u1; ++u) n += out.at<cv::Vec3b>(v, u) != kWhite;
    return n;
  };
  EXPECT_GT(ink(min_u + canvas.image().cols + 2, out.cols), 50);
  EXPECT_GT(ink(0, min_u - 2), 50);
  EXPECT_GT(min_v, 30);  // two title lines above
}

TEST(DrawScaleBar, IsTenMetresLongAtTheCanvasScale) {
  BevCanvas canvas(BevView{60.0, 30.0, 10.0});
  DrawScaleBar(canvas, 10.0);
  const cv::Mat& im = canvas.image();
  const int v = im.rows - 13;
  int first = -1, last = -1;
  for (int u = 0; u < im.cols; ++u)
    if (im.at<cv::Vec3b>(v, u) != kWhite) {
      if (first < 0) first = u;
      last = u;
    }
  ASSERT_GE(first, 0);
  EXPECT_NEAR(last - first, 100, 1);  // 10 m at 10 px/m
}

}  // namespace
}  // namespace mapunc::viz
