// The body's motion: its statistics as drawn, and that the rig moves with it
// in the rendered images while the calibration stays as recorded.
#include "synth/body_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>

#include "common/geometry.hpp"
#include "synth/camera_rig.hpp"
#include "synth/drive_generator.hpp"
#include "tests/synth/marker_render.hpp"
#include "tests/synth/test_drive.hpp"

namespace mapunc::synth {
namespace {

TEST(SynthBodyMotion, IsSmoothAndHasTheSigmaItWasGiven) {
  const BodyMotion m(0.004, 0.002, 0.02, 7);
  double s2[3] = {0, 0, 0}, s1[3] = {0, 0, 0}, max_step = 0.0;
  const int n = 3000;  // 300 s at 10 Hz: the slowest wave (0.3 Hz) 90 times over
  BodyPose prev = m.At(0.0);
  for (int i = 0; i < n; ++i) {
    const BodyPose p = m.At(0.1 * i);
    const double v[3] = {p.pitch_rad, p.roll_rad, p.heave_m};
    for (int k = 0; k < 3; ++k) s1[k] += v[k], s2[k] += v[k] * v[k];
    max_step = std::max(max_step, std::abs(p.pitch_rad - prev.pitch_rad));
    prev = p;
  }
  const double sigma[3] = {0.004, 0.002, 0.02};
  for (int k = 0; k < 3; ++k) {
    const double mean = s1[k] / n;
    const double sd = std::sqrt(s2[k] / n - mean * mean);
    EXPECT_NEAR(sd, sigma[k], 0.2 * sigma[k]) << "component " << k;
    EXPECT_LT(std::abs(mean), 0.2 * sigma[k]) << "component " << k;
  }
  // At most 2 Hz: from one 10 Hz frame to the next a sinusoid of amplitude A
  // moves by at most A 2 pi 2 0.1; the sum of three by at most 3 times that.
  EXPECT_LT(max_step, 3.0 * 0.004 * std::sqrt(2.0 / 3.0) * 2.0 * M_PI * 2.0 * 0.1);
  EXPECT_GT(max_step, 0.0);
}

TEST(SynthBodyMotion, TheSameSeedGivesTheSameMotionAndNoSigmaNone) {
  const BodyMotion a(0.004, 0.004, 0.02, 3), b(0.004, 0.004, 0.02, 3), c(0.004, 0.004, 0.02, 4);
  EXPECT_EQ(a.At(1.7).pitch_rad, b.At(1.7).pitch_rad);
  EXPECT_NE(a.At(1.7).pitch_rad, c.At(1.7).pitch_rad);
  const BodyPose still = BodyMotion(0.0, 0.0, 0.0, 3).At(1.7);
  EXPECT_EQ(still.pitch_rad, 0.0);
  EXPECT_EQ(still.roll_rad, 0.0);
  EXPECT_EQ(still.heave_m, 0.0);
}

// Row of the centroid of a yellow ground marker 11 m ahead in CAM_FRONT.
double MarkerRow(const BodyPose& body) {
  Marking m;
  m.line = {Eigen::Vector2d(110.8, 100.0), Eigen::Vector2d(111.2, 100.0)};
  m.width_m = 0.4;
  m.paint = Paint::kYellow;
  const testing::PixelCentroid c =
      testing::YellowCentroid(testing::RenderMarkerAlone(m, 0, Pose2{100.0, 100.0, 0.0}, body));
  return c.count > 20 ? c.v : -1.0;
}

TEST(SynthBodyMotion, TheRigMovesWithTheBody) {
  ASSERT_EQ(NuScenesRig()[0].channel, "CAM_FRONT");
  const double rest = MarkerRow({});
  ASSERT_GT(rest, 0.0);
  // Nose down by 0.01 rad: the front camera looks lower, the marker rises in
  // its image by about f x 0.01 (f ~ 1266 px); the recorded calibration, which
  // the mapper projects with, does not move.
  const double down = MarkerRow({0.01, 0.0, 0.0});
  ASSERT_GT(down, 0.0);
  const double f = NuScenesRig()[0].fy;
  EXPECT_NEAR(rest - down, f * 0.01, 0.3 * f * 0.01);
}

// nuScenes records the body's pitch and roll in ego_pose.rotation; so does
// the generator, with the heading as it was and the pose still on the ground.
TEST(SynthBodyMotion, TheEgoPoseRecordsThePitchAndRollAndKeepsTheHeading) {
  auto poses = [](double pitch_deg, const std::string& name) {
    SynthOptions o;
    o.out_dir = testing::ScratchDir(name).string();
    o.scenes = 1;
    o.duration_s = 4.0;
    o.write_images = false;
    o.realism.body_pitch_deg = pitch_deg;
    GenerateDrive(o);
    const auto j =
        testing::LoadJson(std::filesystem::path(o.out_dir) / "v1.0-synth" / "ego_pose.json");
    std::filesystem::remove_all(o.out_dir);
    return j;
  };
  const auto still = poses(0.0, "body_still"), moving = poses(0.25, "body_moving");
  ASSERT_EQ(still.size(), moving.size());
  ASSERT_GT(still.size(), 100u);
  double s2 = 0.0;
  for (size_t i = 0; i < still.size(); ++i) {
    const auto q = [](const nlohmann::json& r) {
      return Eigen::Quaterniond(r[0].get<double>(), r[1].get<double>(), r[2].get<double>(),
                                r[3].get<double>());
    };
    const Eigen::Quaterniond a = q(still[i]["rotation"]), b = q(moving[i]["rotation"]);
    EXPECT_NEAR(YawOf(b), YawOf(a), 1e-4);
    EXPECT_EQ(moving[i]["translation"][2].get<double>(), 0.0);
    // The body's tilt: the angle between the two poses' up axes.
    const double tilt = std::acos(
        std::clamp((a * Eigen::Vector3d::UnitZ()).dot(b * Eigen::Vector3d::UnitZ()), -1.0, 1.0));
    s2 += tilt * tilt;
  }
  // Pitch and roll each of sigma 0.25 degrees: the tilt's rms is sqrt(2) sigma.
  const double rms = std::sqrt(s2 / still.size()), sigma = 0.25 * M_PI / 180.0;
  EXPECT_GT(rms, 0.5 * std::sqrt(2.0) * sigma);
  EXPECT_LT(rms, 2.0 * std::sqrt(2.0) * sigma);
}

}  // namespace
}  // namespace mapunc::synth
