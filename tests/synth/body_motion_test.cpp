// The body's motion: its statistics as drawn, and that the rig moves with it
// in the rendered images while the calibration stays as recorded.
#include "synth/body_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "synth/camera_rig.hpp"
#include "tests/synth/marker_render.hpp"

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

}  // namespace
}  // namespace mapunc::synth
