// A bird's-eye-view drawing surface in the ego frame: x forward points up the image, y left
// points left, the ego at the centre, like the figures of the paper.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>

namespace mapunc::viz {

struct BevView {
  double range_x_m = 60.0;  // longitudinal extent shown, centred on the ego
  double range_y_m = 30.0;  // lateral extent shown, centred on the ego
  double px_per_m = 12.0;
  cv::Scalar background{255, 255, 255};  // BGR
};

class BevCanvas {
 public:
  explicit BevCanvas(const BevView& view = BevView());

  /// Pixel of an ego-frame point (sub-pixel; may fall outside the image).
  cv::Point2d ToPixel(const Eigen::Vector2d& ego_xy) const;
  /// Pixel as cv::drawing wants it, with `shift` fractional bits.
  cv::Point ToFixedPixel(const Eigen::Vector2d& ego_xy, int shift = 4) const;
  double PxPerM() const { return view_.px_per_m; }
  const BevView& view() const { return view_; }

  cv::Mat& image() { return image_; }
  const cv::Mat& image() const { return image_; }

  /// A caption at the top-left corner.
  void Title(const std::string& text);

 private:
  BevView view_;
  cv::Mat image_;
};

/// Images side by side (top aligned, white padding, a gap between them).
cv::Mat SideBySide(const std::vector<cv::Mat>& images, int gap_px = 8);

/// The six camera images in the rig's usual mosaic (front-left, front, front-right over
/// back-left, back, back-right), each scaled to `tile_height_px`. `images` is in
/// kCameraChannels order (common/camera_model.hpp); empty images are drawn as grey tiles.
cv::Mat CameraMosaic(const std::vector<cv::Mat>& images, int tile_height_px);

/// Scales an image to a given height, keeping the aspect ratio.
cv::Mat ScaleToHeight(const cv::Mat& image, int height_px);

}  // namespace mapunc::viz
