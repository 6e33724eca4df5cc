#include "mapper_service/camera_set_assembler.hpp"

#include <gtest/gtest.h>

#include "mapping/ground_renderer.hpp"

namespace mapunc::mapper_service {
namespace {

constexpr int64_t kMs = 1'000'000;

AssemblerOptions Options() {
  AssemblerOptions o;
  o.max_skew_ms = 60.0;
  o.set_wait_ms = 100.0;
  o.ego_max_age_ms = 200.0;
  o.rate_hz = 10.0;
  return o;
}

mapping::CameraFrame Frame() {
  mapping::CameraFrame f;
  f.image = cv::Mat(450, 800, CV_8UC1, cv::Scalar(0));
  return f;
}

// One sweep: camera c exposed at t + 8c ms (like nuScenes' rotating trigger),
// all received at wall time `wall` (ms); `skip` is left out.
void Sweep(CameraSetAssembler& a, int64_t t, int64_t wall, int skip = -1) {
  for (int c = 0; c < 6; ++c) {
    if (c == skip) continue;
    ASSERT_TRUE(a.AddImage(kCameraChannels[c], t + 8 * c * kMs, wall, Frame()));
  }
}

TEST(CameraSetAssembler, ASetIsReadyTheMomentItsLastCameraArrives) {
  CameraSetAssembler a(Options());
  a.SetRig(mapping::NuScenesRig());
  const int64_t t0 = 1000 * kMs;
  a.AddEgoPose(t0 - 100 * kMs, {0, 0, 0});
  a.AddEgoPose(t0 + 100 * kMs, {2, 0, 0});
  for (int c = 0; c < 5; ++c) {
    ASSERT_TRUE(a.AddImage(kCameraChannels[c], t0 + 8 * c * kMs, 0, Frame()));
    EXPECT_FALSE(a.TakeReady(0).has_value()) << "camera " << c;  // still waiting
  }
  EXPECT_FALSE(a.AddImage("CAM_UNKNOWN", t0, 0, Frame()));
  ASSERT_TRUE(a.AddImage(kCameraChannels[5], t0 + 40 * kMs, 0, Frame()));
  auto s = a.TakeReady(0);  // no wall time has passed: complete, not timed out
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->set.stamp_ns, t0 + 40 * kMs);  // newest camera
  ASSERT_EQ(s->set.cameras.size(), 6u);
  EXPECT_TRUE(s->missing.empty());
  EXPECT_TRUE(s->ego_ok);
  // Rig order, every exposure stamp kept, ego interpolated at each exposure.
  for (int c = 0; c < 6; ++c) {
    EXPECT_EQ(s->set.cameras[c].calibration.channel, kCameraChannels[c]);
    EXPECT_EQ(s->set.cameras[c].stamp_ns, t0 + 8 * c * kMs);
    EXPECT_TRUE(s->set.cameras[c].has_ego_pose);
  }
  EXPECT_NEAR(s->set.ego_pose.x, 1.0 + 0.4, 1e-9);
  EXPECT_NEAR(s->set.cameras[0].ego_pose.x, 1.0, 1e-9);
  EXPECT_FALSE(a.TakeReady(0).has_value());  // taken once
}

TEST(CameraSetAssembler, AMissingCameraIsLeftOutWhenTheNextSweepBegins) {
  CameraSetAssembler a(Options());
  a.SetRig(mapping::NuScenesRig());
  const int64_t t0 = 1000 * kMs;
  Sweep(a, t0, 0, /*skip=*/3);
  EXPECT_FALSE(a.TakeReady(10 * kMs).has_value());
  // The next sweep's first camera, 83 ms later, closes the incomplete set.
  ASSERT_TRUE(a.AddImage(kCameraChannels[0], t0 + 83 * kMs, 20 * kMs, Frame()));
  auto s = a.TakeReady(20 * kMs);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->set.cameras.size(), 5u);
  ASSERT_EQ(s->missing.size(), 1u);
  EXPECT_EQ(s->missing[0], "CAM_BACK");
  EXPECT_FALSE(s->ego_ok);  // no ego state at all: made, but flagged
}

TEST(CameraSetAssembler, AnIncompleteSetIsTakenAfterSetWait) {
  CameraSetAssembler a(Options());
  a.SetRig(mapping::NuScenesRig());
  Sweep(a, 1000 * kMs, 5 * kMs, /*skip=*/1);
  ASSERT_TRUE(a.OpenSetDeadline().has_value());
  EXPECT_EQ(*a.OpenSetDeadline(), 105 * kMs);  // opened by its first frame at 5 ms
  EXPECT_FALSE(a.TakeReady(104 * kMs).has_value());
  auto s = a.TakeReady(105 * kMs);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->set.cameras.size(), 5u);
  EXPECT_FALSE(a.OpenSetDeadline().has_value());
}

TEST(CameraSetAssembler, TwelveHertzSweepsGiveTenSetsPerSecond) {
  CameraSetAssembler a(Options());
  a.SetRig(mapping::NuScenesRig());
  int taken = 0;
  int64_t last = 0;
  for (int k = 0; k < 120; ++k) {  // 10 s of 12 Hz sweeps
    const int64_t t = 1000 * kMs + k * 1000 * kMs / 12;
    Sweep(a, t, t);
    if (auto s = a.TakeReady(t + 41 * kMs)) {
      ++taken;
      EXPECT_GT(s->set.stamp_ns, last);
      last = s->set.stamp_ns;
      EXPECT_EQ(s->set.cameras.size(), 6u);
    }
  }
  EXPECT_EQ(taken, 100);
  EXPECT_EQ(a.counters().sets_skipped_for_rate, 20u);
  EXPECT_EQ(a.counters().sets_closed, 120u);
}

TEST(CameraSetAssembler, StragglersAndOldFramesAreCountedNotMapped) {
  CameraSetAssembler a(Options());
  a.SetRig(mapping::NuScenesRig());
  const int64_t t0 = 1000 * kMs;
  Sweep(a, t0, 0, /*skip=*/2);
  ASSERT_TRUE(a.TakeReady(200 * kMs).has_value());  // timed out without CAM_FRONT_LEFT
  // CAM_FRONT_LEFT of that sweep arrives after all: too late for it, and it
  // must not open a set of its own.
  ASSERT_TRUE(a.AddImage(kCameraChannels[2], t0 + 16 * kMs, 210 * kMs, Frame()));
  // An older frame of a camera that already delivered a newer one.
  ASSERT_TRUE(a.AddImage(kCameraChannels[0], t0 - 50 * kMs, 210 * kMs, Frame()));
  EXPECT_EQ(a.counters().frames_late, 2u);
  EXPECT_FALSE(a.OpenSetDeadline().has_value());
  EXPECT_FALSE(a.TakeReady(1000 * kMs).has_value());
}

TEST(CameraSetAssembler, WhenTheMapperFallsBehindOnlyTheNewestSetIsMapped) {
  CameraSetAssembler a(Options());
  a.SetRig(mapping::NuScenesRig());
  const int64_t t0 = 1000 * kMs;
  Sweep(a, t0, 0);
  Sweep(a, t0 + 250 * kMs, 0);  // two complete sets queued before the mapper looks
  auto s = a.TakeReady(0);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->set.stamp_ns, t0 + 290 * kMs);
  EXPECT_EQ(a.counters().sets_superseded, 1u);
  EXPECT_FALSE(a.TakeReady(0).has_value());
}

TEST(CameraSetAssembler, AReplayThatStartsOverStartsOver) {
  CameraSetAssembler a(Options());
  a.SetRig(mapping::NuScenesRig());
  Sweep(a, 50'000 * kMs, 0);
  ASSERT_TRUE(a.TakeReady(0).has_value());
  Sweep(a, 1000 * kMs, 0);  // 49 s back in time: a new pass, not 6 late frames
  auto s = a.TakeReady(0);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->set.cameras.size(), 6u);
  EXPECT_EQ(a.counters().frames_late, 0u);
}

}  // namespace
}  // namespace mapunc::mapper_service
