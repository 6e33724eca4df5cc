// Camera image synthesis for generated drives.
//
// The ground (asphalt, paint, kerbs, sidewalks, grass) of a scene is drawn
// once into a top-down texture; each camera image warps it with the exact
// ground-plane homography of that camera pose, fills the sky, then draws
// vehicles, pedestrians, buildings and street lights as solid boxes far to
// near (painter's algorithm, clipped at the near plane), and finally applies
// the camera's exposure and white balance, the weather (night lighting, rain
// haze and streaks) and sensor noise from precomputed tiles at seeded offsets.
// Output is a BGR 8-bit image.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "common/camera_model.hpp"
#include "synth/body_motion.hpp"
#include "synth/road_world.hpp"
#include "synth/traffic.hpp"

namespace mapunc::synth {

enum class Condition { kDay = 0, kNight = 1, kRain = 2 };
const char* ConditionName(Condition c);

/// An agent to draw at one instant.
struct RenderBox {
  Pose2 pose;
  double length_m = 4.5, width_m = 1.8, height_m = 1.5;
  std::array<unsigned char, 3> bgr{200, 200, 200};
  AgentKind kind = AgentKind::kCar;
  int id = 0;
};

/// The agents of `traffic` that exist at scene time `t_s` and lie within
/// `max_range_m` of `ego`, as boxes to draw (replaces `out`'s contents).
void BoxesAt(const Traffic& traffic, double t_s, const Pose2& ego, double max_range_m,
             std::vector<RenderBox>* out);

struct RenderOptions {
  int threads = 1;              // threads that build the per-camera layers (speed only)
  double texture_res_m = 0.06;  // ground texture resolution
  bool sensor_noise = true;     // off only for geometric tests
  bool weather = true;          // haze, streaks, lighting
  bool simd = true;         // AVX2 ground sampling where the CPU has it (same bytes; tests compare)
  double paint_wear = 0.0;  // [0, 1]: share of the paint's contrast worn away (realism.hpp)
  // Per camera of the rig: gains [b, g, r] of its exposure and white balance (realism.hpp);
  // empty: every camera exposes alike.
  std::vector<std::array<double, 3>> camera_gains;
  double boot_lid = 0.0;  // the ego's boot lid in CAM_BACK (own_vehicle.hpp); 0: none
};

class SceneRenderer {
 public:
  /// Prepares the ground texture of `area_min`..`area_max` (global metres) and
  /// the per-camera layers. `seed` fixes the texture and noise patterns.
  SceneRenderer(const World& world, Condition condition, uint64_t seed,
                const std::vector<CameraCalibration>& rig, const Vec2& area_min,
                const Vec2& area_max, const RenderOptions& options = {});
  ~SceneRenderer();

  /// Renders camera `cam` of the rig with the ego at `ego` and its body at
  /// `body` (body_motion.hpp; the rig moves with the body). `noise_key`
  /// selects the noise/streak tile offsets (deterministic per image).
  void Render(int cam, const Pose2& ego, const std::vector<RenderBox>& agents, uint64_t noise_key,
              cv::Mat& out, const BodyPose& body = {}) const;

  const cv::Mat& GroundImage() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mapunc::synth
