#include "mapping/illumination_gain.hpp"

#include <algorithm>

namespace mapunc::mapping {

cv::Mat IlluminationGain(const cv::Mat& background, double asphalt, double max_gain) {
  CV_Assert(background.type() == CV_8UC1 && max_gain >= 1.0);
  cv::Mat gain(background.size(), CV_32F);
  const float hi = static_cast<float>(max_gain);
  for (int r = 0; r < background.rows; ++r) {
    const uint8_t* b = background.ptr<uint8_t>(r);
    float* g = gain.ptr<float>(r);
    for (int c = 0; c < background.cols; ++c)
      g[c] = std::clamp(static_cast<float>(asphalt / std::max<int>(1, b[c])), 1.0f, hi);
  }
  return gain;
}

cv::Mat ScaleByGain(const cv::Mat& tophat, const cv::Mat& gain) {
  CV_Assert(tophat.type() == CV_8UC1 && gain.type() == CV_32F && tophat.size() == gain.size());
  cv::Mat scaled;
  cv::multiply(tophat, gain, scaled, 1.0, CV_8U);
  return scaled;
}

}  // namespace mapunc::mapping
