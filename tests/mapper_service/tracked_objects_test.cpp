#include "mapper_service/tracked_objects.hpp"

#include <gtest/gtest.h>

namespace mapunc::mapper_service {
namespace {

TrackedObjects OneCar(int64_t stamp_ns) {
  TrackedObjects t;
  t.stamp_ns = stamp_ns;
  AgentState a;
  a.id = 7;
  a.x_m = 10.0;
  a.y_m = -2.0;
  a.vx_mps = 5.0;
  a.vy_mps = -1.0;
  a.length_m = 4.5;
  t.agents.push_back(a);
  return t;
}

TEST(TrackedObjectsForTheMask, AreMovedToTheSetsStampByTheirVelocity) {
  const auto at = TracksAt(OneCar(1'000'000'000), 1'100'000'000, 300.0);
  ASSERT_EQ(at.size(), 1u);
  EXPECT_NEAR(at[0].x_m, 10.5, 1e-9);
  EXPECT_NEAR(at[0].y_m, -2.1, 1e-9);
  EXPECT_EQ(at[0].id, 7u);
  const auto before = TracksAt(OneCar(1'000'000'000), 900'000'000, 300.0);  // set older
  ASSERT_EQ(before.size(), 1u);
  EXPECT_NEAR(before[0].x_m, 9.5, 1e-9);
}

TEST(TrackedObjectsForTheMask, StaleOrMissingTracksMaskNothing) {
  EXPECT_TRUE(TracksAt(OneCar(1'000'000'000), 1'400'000'000, 300.0).empty());
  EXPECT_TRUE(TracksAt(TrackedObjects{}, 1'000'000'000, 300.0).empty());  // none received yet
}

}  // namespace
}  // namespace mapunc::mapper_service
