// Each named bad case really breaks what it says: checked with the same
// header reader and decoder the services use, so a case that quietly stays
// valid fails here.
#include "common/bad_samples.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "common/jpeg_header.hpp"

namespace mapunc {
namespace {

std::vector<uint8_t> ValidJpeg() {
  cv::Mat img(90, 160, CV_8UC3);
  cv::randu(img, 0, 255);  // noise: plenty of entropy-coded data to corrupt
  std::vector<uint8_t> out;
  cv::imencode(".jpg", img, out);
  return out;
}

TEST(BadSamples, EveryNameParsesBackToItsCaseAndUnknownNamesDoNot) {
  for (size_t i = 0; i < BadImageCaseNames().size(); ++i)
    EXPECT_EQ(static_cast<size_t>(*ParseBadImageCase(BadImageCaseNames()[i])), i);
  for (size_t i = 0; i < BadTracksCaseNames().size(); ++i)
    EXPECT_EQ(static_cast<size_t>(*ParseBadTracksCase(BadTracksCaseNames()[i])), i);
  EXPECT_FALSE(ParseBadImageCase("nan_position"));
  EXPECT_FALSE(ParseBadTracksCase("truncated"));
}

TEST(BadSamples, ImageCasesBreakTheJpegAsNamed) {
  JpegHeader h;
  std::string error;
  std::vector<uint8_t> j = ValidJpeg();
  ASSERT_TRUE(ReadJpegHeader(j.data(), j.size(), &h, &error));

  MakeBadJpeg(BadImageCase::kNotJpeg, j);
  EXPECT_FALSE(ReadJpegHeader(j.data(), j.size(), &h, &error));

  j = ValidJpeg();
  const size_t n = j.size();
  EXPECT_TRUE(MakeBadJpeg(BadImageCase::kTruncated, j));
  EXPECT_EQ(j.size(), n / 2);
  EXPECT_FALSE(j[j.size() - 2] == 0xFF && j[j.size() - 1] == 0xD9);  // no end-of-image

  j = ValidJpeg();
  EXPECT_TRUE(MakeBadJpeg(BadImageCase::kHugeHeader, j));
  ASSERT_TRUE(ReadJpegHeader(j.data(), j.size(), &h, &error)) << error;
  EXPECT_EQ(h.width, 30000);
  EXPECT_EQ(h.height, 30000);

  j = ValidJpeg();
  const std::vector<uint8_t> before = j;
  EXPECT_TRUE(MakeBadJpeg(BadImageCase::kCorruptMiddle, j));
  ASSERT_TRUE(ReadJpegHeader(j.data(), j.size(), &h, &error)) << error;  // markers intact
  EXPECT_EQ(h.width, 160);
  EXPECT_NE(j, before);
  const cv::Mat good = cv::imdecode(before, cv::IMREAD_COLOR);
  const cv::Mat bad = cv::imdecode(j, cv::IMREAD_COLOR);
  if (!bad.empty()) {
    EXPECT_GT(cv::norm(good, bad, cv::NORM_L1), 0.0);  // decodes, but to other pixels
  }
}

TEST(BadSamples, AFileWithoutAFrameHeaderOrScanIsLeftAsItWasAndSaysSo) {
  std::vector<uint8_t> j = ValidJpeg();
  ASSERT_TRUE(ClaimJpegFrameSize(j, 80, 45));
  JpegHeader h;
  std::string error;
  ASSERT_TRUE(ReadJpegHeader(j.data(), j.size(), &h, &error)) << error;
  EXPECT_EQ(h.width, 80);
  EXPECT_EQ(h.height, 45);

  const std::vector<uint8_t> markers_only = {0xFF, 0xD8, 0xFF, 0xD9};
  j = markers_only;
  EXPECT_FALSE(MakeBadJpeg(BadImageCase::kHugeHeader, j));
  EXPECT_FALSE(MakeBadJpeg(BadImageCase::kCorruptMiddle, j));
  EXPECT_EQ(j, markers_only);
}

}  // namespace
}  // namespace mapunc
