#include "synth/own_vehicle.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::synth {

void DrawBootLid(double rows, double light, cv::Mat& image) {
  if (rows <= 0.0 || image.empty()) return;
  const int w = image.cols, h = image.rows;
  for (int u = 0; u < w; ++u) {
    const double across = 2.0 * (u + 0.5) / w - 1.0;  // -1 .. 1
    const double height = rows * h * (1.0 - (2.0 / 3.0) * across * across);
    const int top = std::clamp(static_cast<int>(std::lround(h - height)), 0, h);
    for (int v = top; v < h; ++v) {
      // 215 grey at the lid's edge (the sky's reflection), 165 at the image's bottom.
      const double depth = height > 0.0 ? (v - top) / height : 0.0;
      const int grey = static_cast<int>(std::lround(light * (215.0 - 50.0 * depth)));
      const auto g = static_cast<unsigned char>(std::clamp(grey, 0, 255));
      const auto b = static_cast<unsigned char>(std::clamp(grey + 4, 0, 255));  // cool paint
      image.at<cv::Vec3b>(v, u) = cv::Vec3b(b, g, g);
    }
  }
}

}  // namespace mapunc::synth
