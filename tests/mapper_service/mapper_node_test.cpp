// Loopback test of mapunc-mapper's node: camera frames, rig and ego state in
// over DDS (localhost profile), maps and health out.
#include "mapper_service/mapper_node.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/mapper_service/mapper_world.hpp"

namespace mapunc::mapper_service {
namespace {

using namespace std::chrono_literals;
using namespace testing;

TEST(MapperNode, CameraFramesInWellFormedMapOut) {
  const MapperServiceConfig c = Config(30);
  World w(c.dds);
  RunningNode run(c);
  ASSERT_TRUE(NodeMatched(w));
  const auto [maps, health, sent] = DriveAllCameras(w, 2.5);
  ASSERT_GE(maps.size(), 5u);
  const msg::ProbVectorMap& m = maps.back();
  EXPECT_TRUE(m.valid());
  EXPECT_EQ(std::string(m.header().frame_id().c_str()), "ego");
  ASSERT_EQ(m.header().input_stamps_ns().size(), 6u);
  // The stamps are those of one published tick.
  bool found = false;
  for (const auto& s : sent) found |= s == m.header().input_stamps_ns();
  EXPECT_TRUE(found);
  EXPECT_EQ(m.class_names().size(), 4u);
  VectorMap core;
  ASSERT_TRUE(dds::FromMsg(m, &core).ok());
  int dividers = 0;
  for (const auto& e : core.elements) {
    EXPECT_EQ(e.vertices.size(), 20u);
    if (e.Label() == MapClass::kDivider) ++dividers;
  }
  EXPECT_GE(dividers, 2);
  ASSERT_FALSE(health.empty());
  EXPECT_EQ(health.back().state(), msg::HEALTH_OK) << health.back().last_error().c_str();
}

// The ego states carry the body's pitch: once a second of them has come, the
// node reads the tilt against them and the mapper undoes it; level states
// leave every map at rest.
TEST(MapperNode, TheBodysTiltInTheEgoStatesIsUndone) {
  for (const bool rocking : {false, true}) {
    const MapperServiceConfig c = Config(34);
    World w(c.dds);
    if (rocking)  // 6 mrad at 1 Hz, as a body on its suspension
      w.body_pitch = [](int64_t t) { return 0.006 * std::sin(2.0 * M_PI * 1e-9 * t); };
    RunningNode run(c);
    ASSERT_TRUE(NodeMatched(w));
    ASSERT_GE(DriveAllCameras(w, 3.0).maps.size(), 5u);
    const NodeCounters n = run.node.counters();
    if (rocking)
      EXPECT_GE(n.maps_tilt_undone, n.maps_published / 3);  // the first second: no slow mean yet
    else
      EXPECT_EQ(n.maps_tilt_undone, 0u);
  }
}

TEST(MapperNode, MissingCameraGivesDegradedAndAMapFromTheRest) {
  const MapperServiceConfig c = Config(31);
  World w(c.dds);
  RunningNode run(c);
  ASSERT_TRUE(w.maps->WaitForMatch(1, 5s));
  std::vector<msg::ProbVectorMap> maps;
  std::vector<msg::ServiceHealth> health;
  std::vector<std::vector<int64_t>> sent;
  Drive(w, {0, 1, 2, 4, 5}, -1, 2.5, &maps, &health, &sent);  // no CAM_BACK
  ASSERT_GE(maps.size(), 5u);
  EXPECT_TRUE(maps.back().valid());
  EXPECT_EQ(maps.back().header().input_stamps_ns().size(), 5u);
  EXPECT_GT(maps.back().elements().size(), 0u);
  ASSERT_FALSE(health.empty());
  EXPECT_EQ(health.back().state(), msg::HEALTH_DEGRADED);
  EXPECT_NE(std::string(health.back().last_error().c_str()).find("CAM_BACK"), std::string::npos)
      << health.back().last_error().c_str();
}

// Drives all six cameras with CAM_FRONT_LEFT sending `w.corrupt_bytes`: the
// others are mapped, and the bad frames are counted on that camera's input.
// Returns the health reports for further checks.
std::vector<msg::ServiceHealth> DriveWithOneBadCamera(World& w, const MapperServiceConfig& c) {
  RunningNode run(c);
  EXPECT_TRUE(w.maps->WaitForMatch(1, 5s));
  std::vector<msg::ProbVectorMap> maps;
  std::vector<msg::ServiceHealth> health;
  std::vector<std::vector<int64_t>> sent;
  Drive(w, {0, 1, 2, 3, 4, 5}, 2, 2.5, &maps, &health, &sent);
  EXPECT_GE(maps.size(), 5u);
  if (!maps.empty()) {
    EXPECT_EQ(maps.back().header().input_stamps_ns().size(), 5u);
  }
  EXPECT_GT(run.node.counters().images_rejected, 3u);
  EXPECT_FALSE(health.empty());
  uint64_t rejected = 0;
  if (!health.empty())
    for (const auto& in : health.back().inputs())
      if (std::string(in.topic().c_str()) == dds::CameraImageTopic("CAM_FRONT_LEFT"))
        rejected = in.rejected();
  EXPECT_GT(rejected, 0u);
  return health;
}

TEST(MapperNode, CorruptJpegIsCountedAndSkipped) {
  const MapperServiceConfig c = Config(32);
  World w(c.dds);
  const std::vector<msg::ServiceHealth> health = DriveWithOneBadCamera(w, c);
  ASSERT_FALSE(health.empty());
  EXPECT_EQ(health.back().state(), msg::HEALTH_DEGRADED);
}

// A valid-looking JPEG whose header claims 30000 x 30000 pixels (a
// decompression bomb: ~900 MB once decoded) is refused from its header, before
// any decode (the reason: image_checks_test), counted on its camera's input;
// the other cameras are mapped.
TEST(MapperNode, AJpegWhoseHeaderDisagreesWithTheRigIsRefusedBeforeDecoding) {
  const MapperServiceConfig c = Config(33);
  World w(c.dds);
  w.corrupt_bytes = Images().data[2];
  bool patched = false;
  for (size_t i = 2; i + 9 < w.corrupt_bytes.size() && !patched; ++i)
    if (w.corrupt_bytes[i] == 0xFF && w.corrupt_bytes[i + 1] == 0xC0) {
      for (size_t k : {i + 5, i + 7})
        w.corrupt_bytes[k] = 30000 >> 8, w.corrupt_bytes[k + 1] = 30000 & 255;
      patched = true;
    }
  ASSERT_TRUE(patched) << "no baseline start-of-frame in the test JPEG";
  DriveWithOneBadCamera(w, c);
}

}  // namespace
}  // namespace mapunc::mapper_service
