// The top-down ground texture of a scene (north up, fixed metres per texel).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "synth/rng.hpp"
#include "synth/road_world.hpp"

namespace mapunc::synth {

class GroundTexture {
 public:
  /// Allocates a texture covering area_min..area_max at `res` metres per texel.
  GroundTexture(const Vec2& area_min, const Vec2& area_max, double res);

  /// Grass, sidewalks, kerbs, asphalt, wear and paint of the world.
  void DrawWorld(const World& world, Rng& rng);
  void ApplyNightLighting(const World& world);
  void ApplyWet();

  void FillPolygon(const std::vector<Vec2>& poly, const cv::Scalar& color);
  void Stroke(const std::vector<Vec2>& line, double width, const cv::Scalar& color);
  void StrokeDashed(const std::vector<Vec2>& line, double width, double on, double off,
                    const cv::Scalar& color);

  /// Homogeneous map from texel (u, v) to global ground (x, y).
  Eigen::Matrix3d WorldFromTexel() const;
  const cv::Mat& Image() const { return image_; }
  cv::Mat& Image() { return image_; }

 private:
  cv::Point Px(const Vec2& p) const;  // texel coordinates << kShift
  Vec2 origin_;                       // global (x, y) of texel (0, 0): top-left
  double res_;
  cv::Mat image_;
};

}  // namespace mapunc::synth
