// The top-down ground texture of a scene (north up, fixed metres per texel).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "synth/rng.hpp"
#include "synth/road_world.hpp"

namespace mapunc::synth {

class GroundTexture {
 public:
  /// Allocates a texture covering area_min..area_max at `res` metres per texel.
  GroundTexture(const Vec2& area_min, const Vec2& area_max, double res);

  /// Grass, sidewalks, kerbs, asphalt, wear and paint of the world, then its realism layers
  /// (synth/realism.hpp: ground materials under the asphalt, repairs over the paint).
  /// `paint_wear` in [0, 1] wears the paint away by that share on average (0: crisp paint),
  /// drawn from its own stream of `wear_seed`.
  void DrawWorld(const World& world, Rng& rng, double paint_wear = 0.0, uint64_t wear_seed = 0);
  /// Multiplies the ground inside the world's shadow polygons by `light` (< 1), with a soft
  /// edge (the penumbra of a sun shadow, ~0.3 m).
  void ApplyShadows(const World& world, double light);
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
  static cv::Scalar MaterialColour(Material m);
  void WearPaint(const cv::Mat& bare, double wear, uint64_t seed);
  cv::Point Px(const Vec2& p) const;  // texel coordinates << kShift
  Vec2 origin_;                       // global (x, y) of texel (0, 0): top-left
  double res_;
  cv::Mat image_;
};

}  // namespace mapunc::synth
