#include "mapping/jpeg_decoder.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mapping/bev_image.hpp"

namespace mapunc::mapping {
namespace {

// A textured frame, so the scan data is long and every pixel matters.
std::vector<uint8_t> TexturedJpeg(int width, int height) {
  cv::Mat img(height, width, CV_8UC3);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(img, img, cv::Size(5, 5), 0);
  std::vector<uint8_t> out;
  cv::imencode(".jpg", img, out, {cv::IMWRITE_JPEG_QUALITY, 85});
  return out;
}

cv::Mat ImDecode(const std::vector<uint8_t>& jpeg, int flag) {
  return cv::imdecode(
      cv::Mat(1, static_cast<int>(jpeg.size()), CV_8UC1, const_cast<uint8_t*>(jpeg.data())), flag);
}

TEST(JpegDecoder, DecodesAsImdecodeDoesAtEachReduction) {
  const std::vector<uint8_t> jpeg = TexturedJpeg(320, 180);
  const std::pair<int, int> flags[] = {{1, cv::IMREAD_GRAYSCALE},
                                       {2, cv::IMREAD_REDUCED_GRAYSCALE_2},
                                       {4, cv::IMREAD_REDUCED_GRAYSCALE_4},
                                       {8, cv::IMREAD_REDUCED_GRAYSCALE_8}};
  for (const auto& [reduction, flag] : flags) {
    std::string error;
    const cv::Mat ours = DecodeJpegGray(jpeg.data(), jpeg.size(), reduction, &error);
    ASSERT_FALSE(ours.empty()) << error;
    const cv::Mat theirs = ImDecode(jpeg, flag);
    ASSERT_EQ(ours.size(), theirs.size()) << "1/" << reduction;
    EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0.0) << "1/" << reduction;
  }
}

// The probe: scan data scrambled between intact markers. cv::imdecode (the
// old path) returns an image for it; libjpeg only warns. Now it is refused.
TEST(JpegDecoder, ACorruptScanWithIntactMarkersIsRefused) {
  std::vector<uint8_t> jpeg = TexturedJpeg(1600, 900);
  size_t sos = 0;
  for (size_t i = 2; i + 1 < jpeg.size(); ++i)
    if (jpeg[i] == 0xFF && jpeg[i + 1] == 0xDA) {
      sos = i;
      break;
    }
  ASSERT_GT(sos, 0u);
  const size_t begin = sos + 2 + ((jpeg[sos + 2] << 8) | jpeg[sos + 3]), end = jpeg.size() - 2;
  for (size_t i = begin + (end - begin) / 3; i < begin + 2 * (end - begin) / 3; ++i)
    jpeg[i] = static_cast<uint8_t>(0xF0 | (i & 0x0E));
  ASSERT_FALSE(ImDecode(jpeg, cv::IMREAD_REDUCED_GRAYSCALE_2).empty())
      << "imdecode refuses it too: the probe no longer shows the old behaviour";
  std::string error;
  EXPECT_TRUE(DecodeJpegGray(jpeg.data(), jpeg.size(), 2, &error).empty());
  EXPECT_NE(error.find("corrupt JPEG"), std::string::npos) << error;
  error.clear();
  EXPECT_TRUE(DecodeToWorkingScale(jpeg, {}, 1600, 900, 2, &error).empty());
  EXPECT_NE(error.find("corrupt JPEG"), std::string::npos) << error;
}

TEST(JpegDecoder, GarbageAndTruncationAreErrorsNotCrashes) {
  const std::vector<uint8_t> jpeg = TexturedJpeg(64, 48);
  std::string error;
  const std::vector<uint8_t> garbage(1000, 0x5A);
  EXPECT_TRUE(DecodeJpegGray(garbage.data(), garbage.size(), 1, &error).empty());
  EXPECT_FALSE(error.empty());
  for (size_t n : {size_t{0}, size_t{2}, jpeg.size() / 3, jpeg.size() - 3}) {
    error.clear();
    EXPECT_TRUE(DecodeJpegGray(jpeg.data(), n, 1, &error).empty()) << n << " bytes";
    EXPECT_FALSE(error.empty()) << n << " bytes";
  }
  EXPECT_TRUE(DecodeJpegGray(jpeg.data(), jpeg.size(), 3, &error).empty());
}

}  // namespace
}  // namespace mapunc::mapping
