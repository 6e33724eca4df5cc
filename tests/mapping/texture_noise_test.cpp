#include "mapping/texture_noise.hpp"

#include <gtest/gtest.h>

namespace mapunc::mapping {
namespace {

TEST(TextureNoise, AboutOneOnEvenGroundAndHigherWhereItIsRough) {
  cv::Mat tophat(100, 100, CV_8UC1);
  cv::RNG rng(3);
  rng.fill(tophat, cv::RNG::UNIFORM, 0, 5);        // even ground: 0-4
  tophat.colRange(70, 100).setTo(cv::Scalar(12));  // rough ground (below the threshold)
  tophat.row(20).setTo(cv::Scalar(60));            // a marking: neither counts nor raises
  const cv::Mat observed(tophat.size(), CV_8UC1, cv::Scalar(255));
  const cv::Mat t = TextureNoise(tophat, observed, 20.0, 9.0);
  ASSERT_EQ(t.type(), CV_32F);
  const double even = t.at<float>(50, 30), rough = t.at<float>(50, 85);
  EXPECT_GT(rough, 3.0 * even);
  EXPECT_NEAR(t.at<float>(21, 30), even, 0.35 * even);  // beside the marking
  // Where nothing was seen there is no measure.
  cv::Mat unseen = observed.clone();
  unseen.rowRange(0, 50).setTo(cv::Scalar(0));
  EXPECT_EQ(TextureNoise(tophat, unseen, 20.0, 9.0).at<float>(10, 10), 0.0f);
}

TEST(TextureNoise, MeanAlongALineSkipsPointsOutsideTheGrid) {
  const BevGrid grid = BevGrid::Make(60.0, 30.0, 0.5);
  cv::Mat field(grid.rows, grid.cols, CV_32F, cv::Scalar(2.0));
  EXPECT_DOUBLE_EQ(MeanAlong(field, {{0.0, 0.0}, {10.0, 1.0}, {500.0, 0.0}}, grid), 2.0);
  EXPECT_DOUBLE_EQ(MeanAlong(field, {{500.0, 0.0}}, grid), 1.0);
}

}  // namespace
}  // namespace mapunc::mapping
