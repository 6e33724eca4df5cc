#include "common/jpeg_header.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace mapunc {
namespace {

std::vector<uint8_t> EncodedJpeg(int width, int height, bool progressive = false) {
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(40, 90, 200));
  std::vector<uint8_t> out;
  cv::imencode(".jpg", img, out, {cv::IMWRITE_JPEG_PROGRESSIVE, progressive ? 1 : 0});
  return out;
}

TEST(JpegHeader, ReadsTheFrameSizeOfARealJpeg) {
  for (const bool progressive : {false, true}) {
    const std::vector<uint8_t> jpeg = EncodedJpeg(320, 180, progressive);
    JpegHeader h;
    std::string error;
    ASSERT_TRUE(ReadJpegHeader(jpeg.data(), jpeg.size(), &h, &error)) << error;
    EXPECT_EQ(h.width, 320);
    EXPECT_EQ(h.height, 180);
    EXPECT_EQ(h.components, 3);
    EXPECT_EQ(h.progressive, progressive);
  }
}

TEST(JpegHeader, ABombClaimingAHugeFrameIsReadWithoutDecoding) {
  // A tiny file whose start-of-frame claims 30000 x 30000: the claim is what is read.
  std::vector<uint8_t> jpeg = EncodedJpeg(16, 16);
  for (size_t i = 2; i + 9 < jpeg.size(); ++i)
    if (jpeg[i] == 0xFF && jpeg[i + 1] == 0xC0) {
      jpeg[i + 5] = 30000 >> 8, jpeg[i + 6] = 30000 & 255;  // height
      jpeg[i + 7] = 30000 >> 8, jpeg[i + 8] = 30000 & 255;  // width
      break;
    }
  JpegHeader h;
  std::string error;
  ASSERT_TRUE(ReadJpegHeader(jpeg.data(), jpeg.size(), &h, &error)) << error;
  EXPECT_EQ(h.width, 30000);
  EXPECT_EQ(h.height, 30000);
}

TEST(JpegHeader, NonJpegsAndBrokenHeadersAreRefusedWithAReason) {
  const std::vector<uint8_t> jpeg = EncodedJpeg(64, 48);
  JpegHeader h;
  std::string error;
  const std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  EXPECT_FALSE(ReadJpegHeader(png.data(), png.size(), &h, &error));
  EXPECT_NE(error.find("not a JPEG"), std::string::npos) << error;
  // Cut inside the headers, before the frame marker.
  EXPECT_FALSE(ReadJpegHeader(jpeg.data(), 24, &h, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(ReadJpegHeader(jpeg.data(), 0, &h, &error));
  // Garbage where a marker belongs.
  std::vector<uint8_t> bad = jpeg;
  bad[2] = 0x00;
  EXPECT_FALSE(ReadJpegHeader(bad.data(), bad.size(), &h, &error));
  EXPECT_NE(error.find("no marker"), std::string::npos) << error;
  // A segment length running past the end of the data.
  bad = jpeg;
  bad[4] = 0xFF, bad[5] = 0xFF;
  EXPECT_FALSE(ReadJpegHeader(bad.data(), bad.size(), &h, &error));
  EXPECT_NE(error.find("past the end"), std::string::npos) << error;
}

}  // namespace
}  // namespace mapunc
