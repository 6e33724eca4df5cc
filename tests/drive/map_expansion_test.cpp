#include "drive/map_expansion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "drive/nuscenes_drive.hpp"
#include "tests/common/scratch_dir.hpp"
#include "tests/drive/nuscenes_fixture.hpp"

namespace mapunc::drive {
namespace {

namespace fs = std::filesystem;

std::string TempFile(const std::string& name) {
  return (mapunc::testing::ScratchRoot() / name).string();
}

ArclinePath Path(Pose2 start, const std::string& shape, double radius, double a, double b,
                 double c) {
  ArclinePath p;
  p.start_pose = start;
  p.shape = shape;
  p.radius = radius;
  p.segment_length[0] = a;
  p.segment_length[1] = b;
  p.segment_length[2] = c;
  return p;
}

TEST(Arcline, StraightPathHasDevkitPointCount) {
  // n = int(max(ceil(L / res) + 1.5, 2)): 10 m at 0.5 m -> 21 evenly spaced poses.
  const ArclinePath p = Path({2.0, 3.0, kPi / 2}, "LSR", 50.0, 0.0, 10.0, 0.0);
  const std::vector<Pose2> d = DiscretizeArclinePath(p, 0.5);
  ASSERT_EQ(d.size(), 21u);
  for (size_t i = 0; i < d.size(); ++i) {
    EXPECT_NEAR(d[i].x, 2.0, 1e-9);
    EXPECT_NEAR(d[i].y, 3.0 + 0.5 * i, 1e-9);
    EXPECT_NEAR(d[i].yaw, kPi / 2, 1e-9);
  }
  EXPECT_EQ(DiscretizeArclinePath(p, 3.0).size(), 5u);  // ceil(3.33) + 1
}

TEST(Arcline, LeftQuarterCircleStaysOnTheCircle) {
  const double r = 12.0;
  const ArclinePath p = Path({0.0, 0.0, 0.0}, "LSL", r, kPi * r / 2, 0.0, 0.0);
  const std::vector<Pose2> d = DiscretizeArclinePath(p, 0.5);
  for (const Pose2& q : d) EXPECT_NEAR(std::hypot(q.x, q.y - r), r, 1e-9);
  EXPECT_NEAR(d.back().x, r, 1e-9);
  EXPECT_NEAR(d.back().y, r, 1e-9);
  EXPECT_NEAR(d.back().yaw, kPi / 2, 1e-9);
}

TEST(Arcline, LeftStraightRightEndsWhereGeometrySays) {
  // Left arc of 90 deg (r = 5), 10 m straight north, right arc of 90 deg: ends heading east
  // at (5 + 5, 5 + 10 + 5).
  const double r = 5.0, q = kPi * r / 2;
  const ArclinePath p = Path({0.0, 0.0, 0.0}, "LSR", r, q, 10.0, q);
  const Pose2 end = ArclinePoseAtLength(p, p.Length());
  EXPECT_NEAR(end.x, 10.0, 1e-9);
  EXPECT_NEAR(end.y, 20.0, 1e-9);
  EXPECT_NEAR(end.yaw, 0.0, 1e-9);
  const std::vector<Pose2> d = DiscretizeArclinePath(p, 0.25);
  EXPECT_NEAR(d.back().x, 10.0, 1e-6);
  EXPECT_NEAR(d.back().y, 20.0, 1e-6);
  // Evenly spaced along the path: consecutive chord lengths never exceed the step.
  const double step = p.Length() / (d.size() - 1);
  for (size_t i = 1; i < d.size(); ++i)
    EXPECT_LE(std::hypot(d[i].x - d[i - 1].x, d[i].y - d[i - 1].y), step + 1e-9);
}

TEST(MapExpansion, LoadsTheStraightRoad) {
  const std::string path = TempFile("straight.json");
  testing::WriteStraightRoadExpansion(path);
  const MapExpansion m = MapExpansion::Load(path);
  EXPECT_EQ(m.road_segments().size(), 1u);
  EXPECT_EQ(m.lane_polygons().size(), 3u);
  EXPECT_EQ(m.ped_crossings().size(), 2u);
  EXPECT_EQ(m.road_dividers().size(), 1u);
  EXPECT_EQ(m.lane_dividers().size(), 2u);
  EXPECT_EQ(m.lanes().size(), 3u);
  const int a1 = m.FindLane("lane-a1");
  ASSERT_GE(a1, 0);
  EXPECT_EQ(m.lanes()[a1].outgoing, std::vector<std::string>{"lane-a2"});
  EXPECT_EQ(m.lanes()[a1].arcline.size(), 1u);
  EXPECT_EQ(m.polygons()[m.road_segments()[0]].exterior.size(), 4u);
  EXPECT_EQ(m.FindLane("nope"), -1);
}

TEST(MapExpansion, DanglingNodeIsReported) {
  const std::string path = TempFile("dangling.json");
  testing::WriteStraightRoadExpansion(path);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
  j["line"][0]["node_tokens"][1] = "ghost-node";
  std::ofstream(path) << j.dump();
  try {
    MapExpansion::Load(path);
    FAIL() << "expected DriveError";
  } catch (const DriveError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("ghost-node"), std::string::npos) << msg;
  }
}

TEST(MapExpansion, MissingLayerIsReported) {
  const std::string path = TempFile("nolayer.json");
  testing::WriteStraightRoadExpansion(path);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
  j.erase("road_segment");
  std::ofstream(path) << j.dump();
  try {
    MapExpansion::Load(path);
    FAIL() << "expected DriveError";
  } catch (const DriveError& e) {
    EXPECT_NE(std::string(e.what()).find("road_segment"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mapunc::drive
