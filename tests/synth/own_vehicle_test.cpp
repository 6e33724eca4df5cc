#include "synth/own_vehicle.hpp"

#include <gtest/gtest.h>

namespace mapunc::synth {
namespace {

cv::Mat Road() { return cv::Mat(900, 1600, CV_8UC3, cv::Scalar(70, 70, 70)); }

TEST(DrawBootLid, NothingWhenTheShareIsZero) {
  cv::Mat image = Road();
  DrawBootLid(0.0, 1.0, image);
  EXPECT_EQ(cv::countNonZero(image.reshape(1) != 70), 0);
}

TEST(DrawBootLid, CurvedEdgeHighestAtTheCentreAndLitByTheSky) {
  cv::Mat image = Road();
  DrawBootLid(0.08, 1.0, image);
  // 8 % of 900 rows at the centre (72), a third of that at the sides (24).
  EXPECT_EQ(image.at<cv::Vec3b>(900 - 70, 800)[1], 215 - 1);  // just below its edge
  EXPECT_EQ(image.at<cv::Vec3b>(900 - 74, 800)[1], 70);       // above it: the road
  EXPECT_EQ(image.at<cv::Vec3b>(900 - 30, 0)[1], 70);
  EXPECT_GT(image.at<cv::Vec3b>(900 - 20, 0)[1], 150);
  EXPECT_LT(image.at<cv::Vec3b>(899, 800)[1], image.at<cv::Vec3b>(900 - 70, 800)[1]);
  cv::Mat night = Road();
  DrawBootLid(0.08, 0.25, night);
  EXPECT_LT(night.at<cv::Vec3b>(899, 800)[1], 60);
}

}  // namespace
}  // namespace mapunc::synth
