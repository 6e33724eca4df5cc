#include "drive/ground_truth_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/common/scratch_dir.hpp"
#include "tests/drive/nuscenes_fixture.hpp"

namespace mapunc::drive {
namespace {

namespace fs = std::filesystem;

const MapExpansion& StraightRoad() {
  static const MapExpansion m = [] {
    const fs::path d = mapunc::testing::FreshScratchDir("straight");
    const std::string path = (d / "straight.json").string();
    testing::WriteStraightRoadExpansion(path);
    return MapExpansion::Load(path);
  }();
  return m;
}

std::vector<const MapElement*> OfClass(const std::vector<MapElement>& els, MapClass c) {
  std::vector<const MapElement*> out;
  for (const auto& e : els)
    if (e.Label() == c) out.push_back(&e);
  return out;
}

double SignedArea(const MapElement& e) {
  double a = 0;
  const size_t n = e.vertices.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& p = e.vertices[i];
    const auto& q = e.vertices[(i + 1) % n];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

// Distance of a point to the outline of an axis-aligned rectangle.
double ToRectOutline(double x, double y, double x0, double y0, double x1, double y1) {
  const double dx = std::min(std::abs(x - x0), std::abs(x - x1));
  const double dy = std::min(std::abs(y - y0), std::abs(y - y1));
  const bool in_x = x >= x0 - 1e-9 && x <= x1 + 1e-9, in_y = y >= y0 - 1e-9 && y <= y1 + 1e-9;
  if (in_x && in_y) return std::min(dx, dy);
  return 1e9;
}

TEST(GroundTruthMap, ElementsFollowTheConventions) {
  const std::vector<MapElement> els = ExtractGroundTruth(StraightRoad(), Pose2{0, 0, 0});
  ASSERT_FALSE(els.empty());
  for (size_t i = 0; i < els.size(); ++i) {
    const MapElement& e = els[i];
    EXPECT_EQ(e.id, i + 1);
    ASSERT_EQ(e.vertices.size(), 20u);
    EXPECT_DOUBLE_EQ(e.score, 1.0);
    double sum = 0;
    for (double p : e.class_probs) {
      EXPECT_TRUE(p == 0.0 || p == 1.0);
      sum += p;
    }
    EXPECT_DOUBLE_EQ(sum, 1.0);
    for (const MapVertex& v : e.vertices) {
      EXPECT_EQ(v.b_x, 0.0);
      EXPECT_EQ(v.b_y, 0.0);
      EXPECT_LE(std::abs(v.x), 30.0 + 1e-9);
      EXPECT_LE(std::abs(v.y), 15.0 + 1e-9);
    }
    if (i > 0) {
      EXPECT_LE(static_cast<int>(els[i - 1].Label()), static_cast<int>(e.Label()));
    }
  }
}

TEST(GroundTruthMap, StraightRoadBoundariesAtKnownY) {
  const std::vector<MapElement> els = ExtractGroundTruth(StraightRoad(), Pose2{0, 0, 0});
  const auto b = OfClass(els, MapClass::kBoundary);
  ASSERT_EQ(b.size(), 2u);
  for (const MapElement* e : b) {
    EXPECT_FALSE(e->closed);
    const double y = e->vertices.front().y;
    EXPECT_NEAR(std::abs(y), 7.0, 1e-9);
    for (const MapVertex& v : e->vertices) EXPECT_NEAR(v.y, y, 1e-9);
    // Clipped to the range shrunk by 0.2 m, so the range edge is not a boundary.
    EXPECT_NEAR(std::abs(e->vertices.front().x), 29.8, 1e-9);
    EXPECT_NEAR(std::abs(e->vertices.back().x), 29.8, 1e-9);
    // Clockwise exterior: the left edge (y = +7) runs forward, the right one backward.
    const double dir = e->vertices.back().x - e->vertices.front().x;
    EXPECT_GT(y > 0 ? dir : -dir, 59.0);
    // Evenly spaced: 59.6 m / 19 steps.
    for (size_t i = 1; i < e->vertices.size(); ++i)
      EXPECT_NEAR(std::abs(e->vertices[i].x - e->vertices[i - 1].x), 59.6 / 19, 1e-9);
  }
}

TEST(GroundTruthMap, DividersClippedAndSplit) {
  const std::vector<MapElement> els = ExtractGroundTruth(StraightRoad(), Pose2{0, 0, 0});
  const auto d = OfClass(els, MapClass::kDivider);
  ASSERT_EQ(d.size(), 4u);  // road divider, lane divider, bulge split into two pieces
  int at0 = 0, at35 = 0, bulge = 0;
  for (const MapElement* e : d) {
    const double y0 = e->vertices.front().y;
    if (std::abs(y0) < 1e-9 && std::abs(e->vertices.back().y) < 1e-9) {
      ++at0;
      EXPECT_NEAR(e->vertices.front().x, -30.0, 1e-9);
      EXPECT_NEAR(e->vertices.back().x, 30.0, 1e-9);
    } else if (std::abs(y0 - 3.5) < 1e-9) {
      ++at35;
    } else {
      ++bulge;
      // Pieces (-30, 14) -> (-25, 15) and (25, 15) -> (30, 14).
      const bool left = e->vertices.front().x < 0;
      EXPECT_NEAR(e->vertices.front().x, left ? -30.0 : 25.0, 1e-9);
      EXPECT_NEAR(e->vertices.front().y, left ? 14.0 : 15.0, 1e-9);
      EXPECT_NEAR(e->vertices.back().x, left ? -25.0 : 30.0, 1e-9);
      EXPECT_NEAR(e->vertices.back().y, left ? 15.0 : 14.0, 1e-9);
    }
  }
  EXPECT_EQ(at0, 1);
  EXPECT_EQ(at35, 1);
  EXPECT_EQ(bulge, 2);
}

TEST(GroundTruthMap, CrossingsAreClosedClockwisePolygons) {
  const std::vector<MapElement> els = ExtractGroundTruth(StraightRoad(), Pose2{0, 0, 0});
  const auto c = OfClass(els, MapClass::kPedCrossing);
  ASSERT_EQ(c.size(), 2u);
  for (const MapElement* e : c) {
    EXPECT_TRUE(e->closed);
    EXPECT_LT(SignedArea(*e), 0.0);  // clockwise
    const bool far = e->vertices.front().x > 20;
    // The far crossing (x in [28, 32]) is cut at the range edge x = 30.
    const double x0 = far ? 28.0 : 10.0, x1 = far ? 30.0 : 14.0;
    double minx = 1e9, maxx = -1e9;
    for (const MapVertex& v : e->vertices) {
      EXPECT_LT(ToRectOutline(v.x, v.y, x0, -7, x1, 7), 1e-9) << v.x << ", " << v.y;
      minx = std::min(minx, v.x);
      maxx = std::max(maxx, v.x);
    }
    EXPECT_NEAR(maxx - minx, x1 - x0, 0.5);
    // V distinct points evenly spaced along the perimeter (36 m / 20 for the near one).
    if (!far) {
      const double area = std::abs(SignedArea(*e));
      EXPECT_GT(area, 0.8 * 4 * 14);
    }
  }
}

TEST(GroundTruthMap, CenterlinesChainedThroughConnectivity) {
  const std::vector<MapElement> els = ExtractGroundTruth(StraightRoad(), Pose2{0, 0, 0});
  const auto c = OfClass(els, MapClass::kCenterline);
  ASSERT_EQ(c.size(), 2u);  // lane-a1 -> lane-a2 is one line, lane-b another
  for (const MapElement* e : c) {
    const double y = e->vertices.front().y;
    EXPECT_NEAR(std::abs(y), 1.75, 1e-9);
    for (const MapVertex& v : e->vertices) EXPECT_NEAR(v.y, y, 1e-9);
    // Driving direction: +x on the left lane, -x on the right lane; full range length.
    EXPECT_NEAR(e->vertices.front().x, y > 0 ? -30.0 : 30.0, 1e-6);
    EXPECT_NEAR(e->vertices.back().x, y > 0 ? 30.0 : -30.0, 1e-6);
  }
}

TEST(GroundTruthMap, MovedAndRotatedEgoSeesTheSameWorld) {
  const Pose2 ego{3.0, -1.0, 0.4};
  const std::vector<MapElement> els = ExtractGroundTruth(StraightRoad(), ego);
  const auto b = OfClass(els, MapClass::kBoundary);
  ASSERT_GE(b.size(), 2u);
  for (const MapElement* e : b)
    for (const MapVertex& v : e->vertices) {
      const Eigen::Vector2d g = ego.ToParent({v.x, v.y});
      EXPECT_NEAR(std::abs(g.y()), 7.0, 1e-6);
      EXPECT_LE(std::abs(v.x), 29.8 + 1e-6);
      EXPECT_LE(std::abs(v.y), 14.8 + 1e-6);
    }
  for (const MapElement* e : OfClass(els, MapClass::kCenterline))
    for (const MapVertex& v : e->vertices)
      EXPECT_NEAR(std::abs(ego.ToParent({v.x, v.y}).y()), 1.75, 0.2);  // simplified at 0.2 m
  for (const MapElement* e : OfClass(els, MapClass::kPedCrossing))
    for (const MapVertex& v : e->vertices) {
      const Eigen::Vector2d g = ego.ToParent({v.x, v.y});
      const double d = std::min(ToRectOutline(g.x(), g.y(), 10, -7, 14, 7),
                                ToRectOutline(g.x(), g.y(), 28, -7, 32, 7));
      // On a crossing's outline, or on the range edge where the range cuts it.
      const bool on_range_edge =
          std::abs(std::abs(v.x) - 30.0) < 1e-6 || std::abs(std::abs(v.y) - 15.0) < 1e-6;
      EXPECT_TRUE(d < 1e-6 || on_range_edge) << g.x() << ", " << g.y();
    }
}

// Lanes and road segments share edges; rotated into the ego frame they become
// nearly collinear, where a polygon union can lose area. Yaws one ulp apart
// must see the same road.
TEST(GroundTruthMap, BoundariesStableUnderUlpChangesOfYaw) {
  const Pose2 base{9.933466539753061, 0.99667110793791869, 0.2};
  size_t expected = 0;
  double yaw = base.yaw;
  for (int k = 0; k < 16; ++k, yaw = std::nextafter(yaw, 1.0)) {
    const auto els = ExtractGroundTruth(StraightRoad(), Pose2{base.x, base.y, yaw});
    const size_t n = OfClass(els, MapClass::kBoundary).size();
    if (k == 0) expected = n;
    EXPECT_EQ(n, expected) << "yaw " << yaw;
  }
  EXPECT_EQ(expected, 2u);
}

TEST(GroundTruthMap, NothingFarFromTheMap) {
  EXPECT_TRUE(ExtractGroundTruth(StraightRoad(), Pose2{1000, 1000, 0}).empty());
}

TEST(GroundTruthMap, OptionsSelectClassesAndVertexCount) {
  GtOptions o;
  o.include_centerline = false;
  o.include_divider = false;
  o.num_vertices = 7;
  const std::vector<MapElement> els = ExtractGroundTruth(StraightRoad(), Pose2{0, 0, 0}, o);
  EXPECT_EQ(OfClass(els, MapClass::kCenterline).size(), 0u);
  EXPECT_EQ(OfClass(els, MapClass::kDivider).size(), 0u);
  EXPECT_EQ(OfClass(els, MapClass::kBoundary).size(), 2u);
  for (const auto& e : els) EXPECT_EQ(e.vertices.size(), 7u);
}

// A road patch with an island (a hole), overlapped by a second road leaving
// the range, and a lane that turns left through a connector on a 10 m arc.
const MapExpansion& IslandAndTurn() {
  static const MapExpansion m = [] {
    using Json = nlohmann::json;
    Json node = Json::array(), polygon = Json::array();
    int n = 0;
    auto nodes = [&](std::vector<std::pair<double, double>> pts) {
      Json t = Json::array();
      for (auto [x, y] : pts) {
        node.push_back({{"token", "n" + std::to_string(n)}, {"x", x}, {"y", y}});
        t.push_back("n" + std::to_string(n++));
      }
      return t;
    };
    polygon.push_back(
        {{"token", "p-island-road"},
         {"exterior_node_tokens", nodes({{-20, -10}, {20, -10}, {20, 10}, {-20, 10}})},
         {"holes", Json::array({{{"node_tokens", nodes({{-5, -2}, {5, -2}, {5, 2}, {-5, 2}})}}})}});
    polygon.push_back({{"token", "p-spur"},
                       {"exterior_node_tokens", nodes({{10, -3}, {40, -3}, {40, 3}, {10, 3}})},
                       {"holes", Json::array()}});
    polygon.push_back({{"token", "p-lane-in"},
                       {"exterior_node_tokens", nodes({{-20, -9}, {0, -9}, {0, -5}, {-20, -5}})},
                       {"holes", Json::array()}});
    polygon.push_back({{"token", "p-conn"},
                       {"exterior_node_tokens", nodes({{0, -9}, {12, -9}, {12, 5}, {0, 5}})},
                       {"holes", Json::array()}});
    const double pi = 3.14159265358979323846;
    Json j = {{"version", "1.3"},
              {"canvas_edge", {100.0, 100.0}},
              {"node", node},
              {"line", Json::array()},
              {"polygon", polygon},
              {"road_segment", Json::array({{{"token", "rs-0"}, {"polygon_token", "p-island-road"}},
                                            {{"token", "rs-1"}, {"polygon_token", "p-spur"}}})},
              {"lane", Json::array({{{"token", "lane-in"}, {"polygon_token", "p-lane-in"}}})},
              {"lane_connector", Json::array({{{"token", "conn"}, {"polygon_token", "p-conn"}}})},
              {"ped_crossing", Json::array()},
              {"road_divider", Json::array()},
              {"lane_divider", Json::array()},
              {"arcline_path_3",
               {{"lane-in", Json::array({{{"start_pose", {-20.0, -7.0, 0.0}},
                                          {"end_pose", {0.0, -7.0, 0.0}},
                                          {"shape", "LSR"},
                                          {"radius", 999.0},
                                          {"segment_length", {0.0, 20.0, 0.0}}}})},
                {"conn", Json::array({{{"start_pose", {0.0, -7.0, 0.0}},
                                       {"end_pose", {10.0, 3.0, pi / 2}},
                                       {"shape", "LSL"},
                                       {"radius", 10.0},
                                       {"segment_length", {pi * 10.0 / 2, 0.0, 0.0}}}})}}},
              {"connectivity",
               {{"lane-in", {{"incoming", Json::array()}, {"outgoing", {"conn"}}}},
                {"conn", {{"incoming", {"lane-in"}}, {"outgoing", Json::array()}}}}}};
    const fs::path d = mapunc::testing::FreshScratchDir("island");
    const std::string path = (d / "island.json").string();
    std::ofstream(path) << j.dump();
    return MapExpansion::Load(path);
  }();
  return m;
}

TEST(GroundTruthMap, UnionWithHoleAndOverlap) {
  GtOptions o;
  o.num_vertices = 100;
  const std::vector<MapElement> els = ExtractGroundTruth(IslandAndTurn(), Pose2{0, 0, 0}, o);
  const auto b = OfClass(els, MapClass::kBoundary);
  // The island is a closed counter-clockwise ring; the outline of road + spur
  // (and the lanes inside it) leaves the range at x = 29.8: one open piece.
  ASSERT_EQ(b.size(), 2u);
  int holes = 0, outer = 0;
  for (const MapElement* e : b) {
    if (e->closed) {
      ++holes;
      EXPECT_GT(SignedArea(*e), 0.0);  // counter-clockwise
      for (const MapVertex& v : e->vertices) EXPECT_LT(ToRectOutline(v.x, v.y, -5, -2, 5, 2), 1e-9);
    } else {
      ++outer;
      EXPECT_NEAR(e->vertices.front().x, 29.8, 1e-9);
      EXPECT_NEAR(e->vertices.back().x, 29.8, 1e-9);
      // Every vertex lies on the union's outline: the road rectangle's or the spur's.
      for (const MapVertex& v : e->vertices) {
        const double d = std::min(ToRectOutline(v.x, v.y, -20, -10, 20, 10),
                                  ToRectOutline(v.x, v.y, 10, -3, 40, 3));
        EXPECT_LT(d, 1e-9) << v.x << ", " << v.y;
        // Nothing of the spur inside the road (x in [10, 20], |y| < 3) survives the union.
        EXPECT_FALSE(v.x > 10.5 && v.x < 19.5 && std::abs(v.y) < 2.5) << v.x << ", " << v.y;
      }
    }
  }
  EXPECT_EQ(holes, 1);
  EXPECT_EQ(outer, 1);
}

TEST(GroundTruthMap, TurningCenterlineFollowsTheArc) {
  const std::vector<MapElement> els = ExtractGroundTruth(IslandAndTurn(), Pose2{0, 0, 0});
  const auto c = OfClass(els, MapClass::kCenterline);
  ASSERT_EQ(c.size(), 1u);  // lane and connector chained
  const MapElement& e = *c[0];
  EXPECT_NEAR(e.vertices.front().x, -20.0, 1e-6);
  EXPECT_NEAR(e.vertices.front().y, -7.0, 1e-6);
  EXPECT_NEAR(e.vertices.back().x, 10.0, 1e-3);
  EXPECT_NEAR(e.vertices.back().y, 3.0, 1e-3);
  // Points past x = 0 lie on the 10 m circle around (0, 3), within the 0.2 m simplification.
  for (const MapVertex& v : e.vertices) {
    if (v.x > 0.5) {
      EXPECT_NEAR(std::hypot(v.x, v.y - 3.0), 10.0, 0.25) << v.x << ", " << v.y;
    }
  }
}

TEST(Resample, OpenAndClosed) {
  const std::vector<Eigen::Vector2d> l = {{0, 0}, {1, 0}, {1, 3}};
  const auto r = ResampleOpen(l, 5);  // length 4: every 1 m
  ASSERT_EQ(r.size(), 5u);
  EXPECT_NEAR(r[1].x(), 1.0, 1e-12);
  EXPECT_NEAR(r[1].y(), 0.0, 1e-12);
  EXPECT_NEAR(r[2].y(), 1.0, 1e-12);
  EXPECT_NEAR(r[4].y(), 3.0, 1e-12);
  const std::vector<Eigen::Vector2d> sq = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  const auto c = ResampleClosed(sq, 8);  // perimeter 4: every 0.5 m, start kept, no duplicate
  ASSERT_EQ(c.size(), 8u);
  EXPECT_NEAR(c[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(c[1].y(), 0.5, 1e-12);
  EXPECT_NEAR(c[7].x(), 0.5, 1e-12);
  EXPECT_NEAR(c[7].y(), 0.0, 1e-12);
}

}  // namespace
}  // namespace mapunc::drive
