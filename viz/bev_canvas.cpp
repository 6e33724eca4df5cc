#include "viz/bev_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mapunc::viz {

BevCanvas::BevCanvas(const BevView& view) : view_(view) {
  const int width = static_cast<int>(std::lround(view.range_y_m * view.px_per_m));
  const int height = static_cast<int>(std::lround(view.range_x_m * view.px_per_m));
  image_ = cv::Mat(height, width, CV_8UC3, view.background);
}

cv::Point2d BevCanvas::ToPixel(const Eigen::Vector2d& p) const {
  return {(0.5 * view_.range_y_m - p.y()) * view_.px_per_m,
          (0.5 * view_.range_x_m - p.x()) * view_.px_per_m};
}

cv::Point BevCanvas::ToFixedPixel(const Eigen::Vector2d& p, int shift) const {
  const cv::Point2d q = ToPixel(p);
  const double f = static_cast<double>(1 << shift);
  // Clamp far-away points so fixed-point arithmetic cannot overflow.
  const double lim = 1e6;
  return {static_cast<int>(std::lround(std::clamp(q.x, -lim, lim) * f)),
          static_cast<int>(std::lround(std::clamp(q.y, -lim, lim) * f))};
}

void BevCanvas::Title(const std::string& text) {
  cv::putText(image_, text, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {40, 40, 40}, 1, cv::LINE_AA);
}

cv::Mat ScaleToHeight(const cv::Mat& image, int height_px) {
  if (image.empty() || image.rows == height_px) return image.clone();
  cv::Mat out;
  const double s = static_cast<double>(height_px) / image.rows;
  cv::resize(image, out,
             cv::Size(std::max(1, static_cast<int>(std::lround(image.cols * s))), height_px), 0, 0,
             cv::INTER_AREA);
  return out;
}

cv::Mat SideBySide(const std::vector<cv::Mat>& images, int gap_px) {
  int width = 0, height = 0;
  for (const auto& im : images) {
    if (im.empty()) continue;
    width += im.cols + (width > 0 ? gap_px : 0);
    height = std::max(height, im.rows);
  }
  cv::Mat out(std::max(height, 1), std::max(width, 1), CV_8UC3, cv::Scalar(255, 255, 255));
  int x = 0;
  for (const auto& im : images) {
    if (im.empty()) continue;
    cv::Mat bgr = im;
    if (im.channels() == 1) cv::cvtColor(im, bgr, cv::COLOR_GRAY2BGR);
    bgr.copyTo(out(cv::Rect(x, 0, bgr.cols, bgr.rows)));
    x += bgr.cols + gap_px;
  }
  return out;
}

cv::Mat CameraMosaic(const std::vector<cv::Mat>& images, int tile_height_px) {
  // kCameraChannels order: FRONT, FRONT_RIGHT, FRONT_LEFT, BACK, BACK_LEFT, BACK_RIGHT.
  const int layout[2][3] = {{2, 0, 1}, {4, 3, 5}};
  const int tile_w = tile_height_px * 16 / 9;
  cv::Mat out(2 * tile_height_px, 3 * tile_w, CV_8UC3, cv::Scalar(200, 200, 200));
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) {
      const int i = layout[r][c];
      if (i >= static_cast<int>(images.size()) || images[i].empty()) continue;
      cv::Mat tile;
      cv::resize(images[i], tile, cv::Size(tile_w, tile_height_px), 0, 0, cv::INTER_AREA);
      if (tile.channels() == 1) cv::cvtColor(tile, tile, cv::COLOR_GRAY2BGR);
      tile.copyTo(out(cv::Rect(c * tile_w, r * tile_height_px, tile_w, tile_height_px)));
    }
  }
  return out;
}

}  // namespace mapunc::viz
