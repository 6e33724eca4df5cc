#include "mapping/road_cut_memory.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/shipped_config.hpp"

namespace mapunc::mapping {
namespace {

using mapunc::testing::ShippedMapperOptions;

StreamingOptions Options() {
  StreamingOptions o = ShippedMapperOptions().streaming;
  o.piece_cut_decay = 0.9;
  o.piece_cut_min_evidence = 3.0;
  o.piece_cut_match_m = 2.0;
  return o;
}

// The ego drives along global +x at 1 m per frame; a road piece ends at
// global x = 100, found (ego frame) at `noise` along the road from there.
Pose2 EgoAt(int frame) { return {80.0 + frame, 5.0, 0.0}; }
RoadCut FoundAt(const Pose2& ego, double global_x, double noise = 0.0) {
  return {ego.FromParent({global_x + noise, 8.0}), {1.0, 0.0}, true};
}

TEST(RoadCutMemory, ACutFoundOnceIsNotMade) {
  RoadCutMemory m(Options(), 60.0, 30.0);
  EXPECT_TRUE(m.Update({FoundAt(EgoAt(0), 100.0)}, EgoAt(0)).empty());
  for (int k = 1; k < 10; ++k) EXPECT_TRUE(m.Update({}, EgoAt(k)).empty()) << k;
}

TEST(RoadCutMemory, ACutFoundRepeatedlyIsMadeAtTheMeanPlaceAlsoWhenNotFound) {
  RoadCutMemory m(Options(), 60.0, 30.0);
  const double noise[] = {0.6, -0.4, 0.1, -0.3};
  std::vector<RoadCut> made;
  for (int k = 0; k < 4; ++k) made = m.Update({FoundAt(EgoAt(k), 100.0, noise[k])}, EgoAt(k));
  ASSERT_EQ(made.size(), 1u);  // evidence 1 + 0.9 + 0.81 + 0.729 = 3.44 after four
  // Not found in the next frame (a car hides it): still made, where it is on the ground.
  made = m.Update({}, EgoAt(4));
  ASSERT_EQ(made.size(), 1u);
  const Eigen::Vector2d global = EgoAt(4).ToParent(made[0].point);
  EXPECT_NEAR(global.x(), 100.0, 0.05);  // the mean of the four findings is 100.0
  EXPECT_NEAR(std::abs(made[0].dir.x()), 1.0, 1e-9);
}

TEST(RoadCutMemory, RememberedCutsAreGivenInTheCurrentEgoFrame) {
  RoadCutMemory m(Options(), 60.0, 30.0);
  const Pose2 a{80.0, 5.0, 0.5}, b{82.0, 6.0, -0.3};
  // Found from pose a: the road's direction, global +x, as seen from a.
  const RoadCut found{a.FromParent({100.0, 8.0}), {std::cos(0.5), -std::sin(0.5)}, true};
  for (int k = 0; k < 4; ++k) m.Update({found}, a);
  const std::vector<RoadCut> made = m.Update({}, b);
  ASSERT_EQ(made.size(), 1u);
  EXPECT_NEAR((made[0].point - b.FromParent({100.0, 8.0})).norm(), 0.0, 1e-9);
  EXPECT_NEAR(made[0].dir.x(), std::cos(0.3), 1e-9);  // global +x as seen from b
  EXPECT_NEAR(made[0].dir.y(), std::sin(0.3), 1e-9);
}

TEST(RoadCutMemory, EvidenceFadesWhenNoLongerFound) {
  RoadCutMemory m(Options(), 60.0, 30.0);
  for (int k = 0; k < 10; ++k) m.Update({FoundAt(EgoAt(k), 100.0)}, EgoAt(k));
  int frames_made = 0;
  for (int k = 10; k < 40; ++k) frames_made += !m.Update({}, EgoAt(k)).empty();
  // Evidence 6.5 after ten findings falls below 3 after eight more frames.
  EXPECT_EQ(frames_made, 7);
}

TEST(RoadCutMemory, FindingsFarApartAlongTheRoadOrOnACrossRoadAreSeparateCuts) {
  RoadCutMemory m(Options(), 60.0, 30.0);
  std::vector<RoadCut> made;
  for (int k = 0; k < 4; ++k) {
    const Pose2 ego = EgoAt(k);
    // Alternating 3 m apart: neither place is found often enough.
    const double x = k % 2 ? 103.0 : 100.0;
    RoadCut cross{ego.FromParent({95.0, 8.0}), {0.0, 1.0}, true};  // a cross road's cut
    made = m.Update({FoundAt(ego, x), cross}, ego);
  }
  ASSERT_EQ(made.size(), 1u);
  EXPECT_NEAR(std::abs(made[0].dir.y()), 1.0, 1e-9);
  EXPECT_EQ(m.size(), 3u);
}

TEST(RoadCutMemory, CutsLeavingTheRangeAreForgottenAndResetForgetsAll) {
  RoadCutMemory m(Options(), 60.0, 30.0);
  for (int k = 0; k < 5; ++k) m.Update({FoundAt(EgoAt(k), 100.0)}, EgoAt(k));
  EXPECT_EQ(m.size(), 1u);
  EXPECT_TRUE(m.Update({}, Pose2{140.0, 5.0, 0.0}).empty());  // 40 m behind: out of range
  EXPECT_EQ(m.size(), 0u);
  for (int k = 0; k < 5; ++k) m.Update({FoundAt(EgoAt(k), 100.0)}, EgoAt(k));
  m.Reset();
  EXPECT_EQ(m.size(), 0u);
  EXPECT_TRUE(m.Update({}, EgoAt(5)).empty());
}

}  // namespace
}  // namespace mapunc::mapping
