#include "mapping/illumination_gain.hpp"

#include <gtest/gtest.h>

namespace mapunc::mapping {
namespace {

TEST(IlluminationGain, RaisesWhatLiesInAShadowUpToTheCapAndNothingElse) {
  // Columns: the ego's asphalt (60), a shadow at half its light (30), a deep one (10),
  // sunlit concrete (120), and a cell of 0 (no division by zero).
  cv::Mat background = (cv::Mat_<uint8_t>(1, 5) << 60, 30, 10, 120, 0);
  const cv::Mat gain = IlluminationGain(background, 60.0, 3.0);
  ASSERT_EQ(gain.type(), CV_32F);
  EXPECT_FLOAT_EQ(gain.at<float>(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(gain.at<float>(0, 1), 2.0f);
  EXPECT_FLOAT_EQ(gain.at<float>(0, 2), 3.0f);  // 6, capped
  EXPECT_FLOAT_EQ(gain.at<float>(0, 3), 1.0f);  // never dimmed
  EXPECT_FLOAT_EQ(gain.at<float>(0, 4), 3.0f);
  // A cap of 1 changes nothing.
  const cv::Mat off = IlluminationGain(background, 60.0, 1.0);
  for (int c = 0; c < 5; ++c) EXPECT_FLOAT_EQ(off.at<float>(0, c), 1.0f);
}

TEST(IlluminationGain, ScaleByGainRoundsAndSaturates) {
  cv::Mat tophat = (cv::Mat_<uint8_t>(1, 3) << 10, 21, 200);
  cv::Mat gain = (cv::Mat_<float>(1, 3) << 1.0f, 2.5f, 2.0f);
  const cv::Mat s = ScaleByGain(tophat, gain);
  ASSERT_EQ(s.type(), CV_8UC1);
  EXPECT_EQ(s.at<uint8_t>(0, 0), 10);
  EXPECT_EQ(s.at<uint8_t>(0, 1), 52);  // 52.5, rounded to even
  EXPECT_EQ(s.at<uint8_t>(0, 2), 255);
}

}  // namespace
}  // namespace mapunc::mapping
