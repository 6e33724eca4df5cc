#include "mapping/geometric_mapper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "mapping/ground_renderer.hpp"

namespace mapunc::mapping {
namespace {

CameraSet RenderSet(const GroundScene& scene, const Pose2& pose, bool jpeg, double noise = 3.0) {
  CameraSet set;
  set.ego_pose = pose;
  set.stamp_ns = 1'000'000'000;
  int k = 0;
  for (const auto& cal : NuScenesRig()) {
    CameraFrame f;
    f.calibration = cal;
    f.stamp_ns = set.stamp_ns + 5'000'000 * k;
    cv::Mat img = RenderCamera(cal, scene, pose, noise, 11 + k++);
    if (jpeg) {
      std::vector<uint8_t> buf;
      cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, 90});
      f.jpeg = buf;
    } else {
      f.image = img;
    }
    set.cameras.push_back(f);
  }
  return set;
}

const MapElement* Nearest(const VectorMap& map, MapClass cls, double y, double* dist) {
  const MapElement* best = nullptr;
  *dist = 1e9;
  for (const auto& e : map.elements) {
    if (e.Label() != cls || e.vertices.empty()) continue;
    double s = 0;
    for (const auto& v : e.vertices) s += std::abs(v.y - y);
    s /= e.vertices.size();
    if (s < *dist) *dist = s, best = &e;
  }
  return best;
}

TEST(GeometricMapper, FindsDividersBoundariesAndCrossingOfARenderedRoad) {
  const GroundScene scene = StraightRoad(7.0, {-3.5, 0.0, 3.5}, true, 12.0);
  auto mapper = CreateMapper(MapperOptions{});
  VectorMap map;
  MapReport rep;
  ASSERT_TRUE(mapper->Map(RenderSet(scene, {0, 0, 0}, true), &map, &rep));
  EXPECT_EQ(rep.cameras_used, 6);
  EXPECT_EQ(map.input_stamps_ns.size(), 6u);
  for (const auto& e : map.elements) {
    std::printf("cls %d score %.2f closed %d n %zu: (%.1f,%.1f b %.2f %.2f) .. (%.1f,%.1f b %.2f %.2f)\n",
                static_cast<int>(e.Label()), e.score, e.closed, e.vertices.size(),
                e.vertices.front().x, e.vertices.front().y, e.vertices.front().b_x,
                e.vertices.front().b_y, e.vertices.back().x, e.vertices.back().y,
                e.vertices.back().b_x, e.vertices.back().b_y);
  }
  for (double y : {-3.5, 0.0, 3.5}) {
    double d;
    ASSERT_NE(Nearest(map, MapClass::kDivider, y, &d), nullptr) << y;
    EXPECT_LT(d, 0.3) << "divider at y=" << y;
  }
  for (double y : {-7.0, 7.0}) {
    double d;
    ASSERT_NE(Nearest(map, MapClass::kBoundary, y, &d), nullptr) << y;
    EXPECT_LT(d, 0.5) << "boundary at y=" << y;
  }
  int crossings = 0;
  for (const auto& e : map.elements) {
    if (e.Label() != MapClass::kPedCrossing) continue;
    ++crossings;
    EXPECT_TRUE(e.closed);
    double cx = 0;
    for (const auto& v : e.vertices) cx += v.x;
    EXPECT_NEAR(cx / e.vertices.size(), 12.0, 0.6);
  }
  EXPECT_EQ(crossings, 1);
  for (const auto& e : map.elements) {
    EXPECT_EQ(e.vertices.size(), 20u);
    double sum = 0;
    for (double p : e.class_probs) sum += p;
    EXPECT_NEAR(sum, 1.0, 1e-9);
    for (const auto& v : e.vertices) {
      EXPECT_GT(v.b_x, 0);
      EXPECT_GT(v.b_y, 0);
      EXPECT_LE(std::abs(v.x), 30.0 + 1e-6);
      EXPECT_LE(std::abs(v.y), 15.0 + 1e-6);
    }
  }
}

}  // namespace
}  // namespace mapunc::mapping
