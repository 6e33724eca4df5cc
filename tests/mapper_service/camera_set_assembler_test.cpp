#include "mapper_service/camera_set_assembler.hpp"

#include <gtest/gtest.h>

#include "mapping/ground_renderer.hpp"

namespace mapunc::mapper_service {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(CameraSetAssembler, LateCameraIsLeftOutAndEveryStampIsKept) {
  CameraSetAssembler a(60.0, 300.0, 200.0);
  a.SetRig(mapping::NuScenesRig());
  const int64_t t0 = 1000 * kMs;
  for (int c = 0; c < 6; ++c) {
    const int64_t stamp = c == 3 ? t0 - 120 * kMs : t0 + 7 * c * kMs;  // CAM_BACK is late
    ASSERT_TRUE(a.AddImage(kCameraChannels[c], stamp, {0xFF, 0xD8, 0xFF, 0xD9}, {}));
  }
  EXPECT_FALSE(a.AddImage("CAM_UNKNOWN", t0, {1}, {}));
  a.AddEgoPose(t0 - 100 * kMs, {0, 0, 0});
  a.AddEgoPose(t0 + 100 * kMs, {2, 0, 0});
  auto s = a.Assemble();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->set.stamp_ns, t0 + 35 * kMs);  // newest camera
  ASSERT_EQ(s->set.cameras.size(), 5u);
  ASSERT_EQ(s->missing.size(), 1u);
  EXPECT_EQ(s->missing[0], "CAM_BACK");
  EXPECT_TRUE(s->ego_ok);
  // Interpolated ego pose at the reference and at each exposure.
  EXPECT_NEAR(s->set.ego_pose.x, 1.0 + 0.35, 1e-9);
  EXPECT_TRUE(s->set.cameras[0].has_ego_pose);
  EXPECT_NEAR(s->set.cameras[0].ego_pose.x, 1.0, 1e-9);
  // Nothing new: no second set.
  EXPECT_FALSE(a.Assemble().has_value());
  ASSERT_TRUE(a.AddImage("CAM_FRONT", t0 + 100 * kMs, {0xFF, 0xD8, 0xFF, 0xD9}, {}));
  s = a.Assemble();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->set.cameras.size(), 1u);  // the others are now more than 60 ms older
}

TEST(CameraSetAssembler, WithoutEgoStateTheSetIsStillMadeButFlagged) {
  CameraSetAssembler a(60.0, 300.0, 200.0);
  a.SetRig(mapping::NuScenesRig());
  ASSERT_TRUE(a.AddImage("CAM_FRONT", 5 * kMs, {0xFF, 0xD8, 0xFF, 0xD9}, {}));
  auto s = a.Assemble();
  ASSERT_TRUE(s.has_value());
  EXPECT_FALSE(s->ego_ok);
  EXPECT_FALSE(s->set.cameras[0].has_ego_pose);
}

}  // namespace
}  // namespace mapunc::mapper_service
