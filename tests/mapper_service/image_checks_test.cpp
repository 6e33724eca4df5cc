#include "mapper_service/image_checks.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "common/nuscenes_rig.hpp"

namespace mapunc::mapper_service {
namespace {

std::vector<uint8_t> Jpeg(int width, int height) {
  std::vector<uint8_t> out;
  cv::imencode(".jpg", cv::Mat(height, width, CV_8UC3, cv::Scalar(90, 90, 90)), out);
  return out;
}

TEST(ImageChecks, AJpegOfTheCalibratedSizePasses) {
  const CameraCalibration cal = NuScenesRig()[0];
  EXPECT_EQ(JpegHeaderMismatch(Jpeg(cal.width, cal.height), cal), "");
}

TEST(ImageChecks, AHeaderClaimingAnotherSizeIsNamedWithBothSizes) {
  const CameraCalibration cal = NuScenesRig()[0];
  std::vector<uint8_t> bomb = Jpeg(16, 16);
  for (size_t i = 2; i + 9 < bomb.size(); ++i)
    if (bomb[i] == 0xFF && bomb[i + 1] == 0xC0) {
      for (size_t k : {i + 5, i + 7}) bomb[k] = 30000 >> 8, bomb[k + 1] = 30000 & 255;
      break;
    }
  EXPECT_EQ(JpegHeaderMismatch(bomb, cal), "JPEG header says 30000x30000, the camera rig says " +
                                               std::to_string(cal.width) + "x" +
                                               std::to_string(cal.height));
  EXPECT_NE(JpegHeaderMismatch({0x89, 'P', 'N', 'G'}, cal).find("not a JPEG"), std::string::npos);
}

}  // namespace
}  // namespace mapunc::mapper_service
