#include "mapping/body_tilt.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mapunc::mapping {
namespace {

constexpr int64_t kTick = 100'000'000;  // 10 Hz, as the ego-state topic

Eigen::Quaterniond Orientation(double yaw, double pitch, double roll) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
}

// A road that climbs at a steady 3 degrees while the ego turns: the cameras
// ride on it, so it is no tilt against the road.
TEST(BodyTilt, TheRoadsSlopeAndTheHeadingAreNoTilt) {
  BodyTilt tilt(2.0);
  for (int k = 0; k <= 40; ++k) tilt.Add(k * kTick, Orientation(0.05 * k, 0.052, 0.0));
  const auto a = tilt.At(40 * kTick);
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->pitch_rad, 0.0, 2e-4);
  EXPECT_NEAR(a->roll_rad, 0.0, 2e-4);
}

// Level for two seconds, then the body pitches nose down and rolls: against
// the window's mean (21 samples, one of them tilted) that is 20/21 of it, in
// the convention of BodyWarps, whatever the heading.
TEST(BodyTilt, TheBodysPitchAndRollShowAgainstTheWindowsMean) {
  BodyTilt tilt(2.0);
  for (int k = 0; k < 40; ++k) tilt.Add(k * kTick, Orientation(1.2, 0.0, 0.0));
  const double pitch = 0.006, roll = -0.004;
  tilt.Add(40 * kTick, Orientation(1.2, pitch, roll));
  const auto a = tilt.At(40 * kTick);
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->pitch_rad, pitch * 20.0 / 21.0, 1e-5);
  EXPECT_NEAR(a->roll_rad, roll * 20.0 / 21.0, 1e-5);
  // Half-way to the last sample the orientation is interpolated.
  const auto half = tilt.At(40 * kTick - kTick / 2);
  ASSERT_TRUE(half.has_value());
  EXPECT_NEAR(half->pitch_rad, 0.5 * pitch, 2e-4);
}

// The cameras of a set are usually a little newer than the last ego state:
// the tilt goes on as the last two poses moved, for at most 150 ms.
TEST(BodyTilt, ASetNewerThanTheLastPoseIsExtrapolatedALittle) {
  BodyTilt tilt(2.0);
  for (int k = 0; k < 20; ++k) tilt.Add(k * kTick, Orientation(0.0, 0.0, 0.0));
  tilt.Add(20 * kTick, Orientation(0.0, 0.002, 0.0));
  tilt.Add(21 * kTick, Orientation(0.0, 0.004, 0.0));
  const auto at = tilt.At(21 * kTick);
  const auto ahead = tilt.At(21 * kTick + kTick / 2);
  ASSERT_TRUE(at.has_value());
  ASSERT_TRUE(ahead.has_value());
  EXPECT_NEAR(ahead->pitch_rad - at->pitch_rad, 0.001, 5e-5);
  EXPECT_FALSE(tilt.At(21 * kTick + 2 * kTick).has_value()) << "200 ms past the last pose";
}

// A pose 5 degrees off its window's mean is no body on its suspension (a
// glitch, or the road's slope changing faster than the window follows): no
// tilt, rather than a ground projected 5 degrees wrong.
TEST(BodyTilt, MoreTiltThanASuspensionAllowsIsNone) {
  BodyTilt tilt(2.0);
  for (int k = 0; k < 20; ++k) tilt.Add(k * kTick, Orientation(0.0, 0.0, 0.0));
  tilt.Add(20 * kTick, Orientation(0.0, 0.09, 0.0));
  EXPECT_FALSE(tilt.At(20 * kTick).has_value());
  tilt.Add(21 * kTick, Orientation(0.0, 0.0, 0.0));
  EXPECT_TRUE(tilt.At(21 * kTick).has_value());
}

TEST(BodyTilt, NoTiltWithoutHalfAWindowOfPosesAndAReplayStartsOver) {
  BodyTilt tilt(2.0);
  EXPECT_FALSE(tilt.At(0).has_value());
  tilt.Add(0, Orientation(0.0, 0.0, 0.0));
  EXPECT_FALSE(tilt.At(5'000'000'000).has_value()) << "the only pose is older than the window";
  EXPECT_FALSE(BodyTilt(0.0).At(0).has_value()) << "a window of 0 is off";
  // One pose is no slow mean: its tilt is not known.
  tilt.Add(kTick, Orientation(0.0, 0.01, 0.0));
  EXPECT_FALSE(tilt.At(kTick).has_value()) << "less than half the window of poses";
  // Time jumps back by more than the window (a replay started over): the new
  // poses start a history of their own. Were they ignored as late, there
  // would be no pose in their window.
  for (int k = 100; k <= 120; ++k) tilt.Add(k * kTick, Orientation(0.0, 0.0, 0.0));
  for (int k = 10; k < 25; ++k) tilt.Add(k * kTick, Orientation(0.0, 0.0, 0.0));
  tilt.Add(25 * kTick, Orientation(0.0, 0.01, 0.0));
  const auto a = tilt.At(25 * kTick);
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->pitch_rad, 0.01 * 15.0 / 16.0, 1e-5);
}

}  // namespace
}  // namespace mapunc::mapping
