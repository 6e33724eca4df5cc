#include "mapping/geometric_mapper.hpp"

#include <gtest/gtest.h>
#include <malloc.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "mapping/ground_renderer.hpp"
#include "tests/support/shipped_config.hpp"
#include "tests/support/textured_ground.hpp"

namespace mapunc::mapping {
namespace {

using mapunc::testing::ShippedMapperOptions;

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

// Bytes the process holds from malloc (the arenas' in-use blocks and mmapped ones).
size_t HeapInUse() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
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
  auto mapper = CreateMapper(ShippedMapperOptions());
  VectorMap map;
  MapReport rep;
  ASSERT_TRUE(mapper->Map(RenderSet(scene, {0, 0, 0}, true), &map, &rep));
  EXPECT_EQ(rep.cameras_used, 6);
  EXPECT_EQ(map.input_stamps_ns.size(), 6u);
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

// Mean b across the (lengthwise) lines behind the ego, where the cameras'
// geometry sets it (along a line b is the line's piece ends, camera-free).
double MeanBehindB(const VectorMap& map) {
  double s = 0;
  int n = 0;
  for (const auto& e : map.elements)
    for (const auto& v : e.vertices)
      if (v.x < -12.0) s += v.b_y, ++n;
  return n ? s / n : 0.0;
}

// The body tilted on its suspension tilts the cameras, while the set's
// calibration stays as recorded; told the tilt (from the ego pose), the
// mapper samples the BEV as the cameras saw the road.
TEST(GeometricMapper, TheBodysTiltFromTheEgoPoseIsUndoneInTheBev) {
  const GroundScene scene = mapunc::testing::TexturedGround();
  const double pitch = 0.008, roll = 0.005;
  const Eigen::Quaterniond body(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  const CameraSet rest = RenderSet(scene, {0, 0, 0}, false, 0.0);
  CameraSet tilted = rest;
  for (auto& f : tilted.cameras) {
    CameraCalibration moved = f.calibration;  // where the camera really looked
    moved.sensor_to_ego.rotation = body * moved.sensor_to_ego.rotation;
    moved.sensor_to_ego.translation = body * moved.sensor_to_ego.translation;
    f.image = RenderCamera(moved, scene, tilted.ego_pose, 0.0, 11);
  }
  MapperOptions opt = ShippedMapperOptions();
  opt.streaming.enabled = false;
  ASSERT_GT(opt.bev.pose_tilt_window_s, 0.0) << "shipped on";
  auto bev_of = [&](const CameraSet& set) {
    GeometricMapper mapper(opt);
    VectorMap map;
    MapReport rep;
    EXPECT_TRUE(mapper.Map(set, &map, &rep));
    return std::make_pair(mapper.last_bev(), rep);
  };
  const auto [at_rest, rest_rep] = bev_of(rest);
  const auto [as_recorded, plain_rep] = bev_of(tilted);
  tilted.body_tilt = BodyTiltAngles{pitch, roll};
  const auto [undone, undone_rep] = bev_of(tilted);
  EXPECT_EQ(plain_rep.body_pitch_rad, 0.0);
  EXPECT_EQ(undone_rep.body_pitch_rad, pitch);
  auto difference = [](const BevImage& a, const BevImage& b) {
    double s = 0;
    int n = 0;
    for (int i = 0; i < a.gray.rows * a.gray.cols; ++i)
      if (a.observed.data[i] && b.observed.data[i])
        s += std::abs(a.gray.data[i] - b.gray.data[i]), ++n;
    return n ? s / n : 1e9;
  };
  EXPECT_LT(difference(undone, at_rest), 0.6 * difference(as_recorded, at_rest));
}

// A frame whose body tilt is not known (no pose history: the first second,
// a single recorded frame) may have the body tilted by anything its
// suspension allows: its b carries the rig's whole pose prior, a frame whose
// tilt is known (here: level) the calibrated share of it.
TEST(GeometricMapper, AFrameWhoseTiltIsUnknownIsLessSureThanOneWhoseTiltIsKnown) {
  const GroundScene scene = StraightRoad(7.0, {-3.5, 0.0, 3.5}, true, 12.0);
  MapperOptions opt = ShippedMapperOptions();
  opt.streaming.enabled = false;
  ASSERT_TRUE(opt.uncertainty.scale_pose_prior);
  auto mean_b = [&](bool tilt_known) {
    CameraSet set = RenderSet(scene, {0, 0, 0}, false);
    if (tilt_known) set.body_tilt = BodyTiltAngles{};  // level
    GeometricMapper mapper(opt);
    VectorMap map;
    MapReport rep;
    EXPECT_TRUE(mapper.Map(set, &map, &rep));
    double sum = 0;
    int n = 0;
    for (const auto& e : map.elements)
      for (const auto& v : e.vertices) sum += v.b_x + v.b_y, n += 2;
    EXPECT_GT(n, 0);
    return n ? sum / n : 0.0;
  };
  EXPECT_GT(mean_b(false), 1.05 * mean_b(true));
}

TEST(GeometricMapper, GoesOnWithoutACameraAndLeavesItsAreaUnsure) {
  const GroundScene scene = StraightRoad(7.0, {-3.5, 0.0, 3.5}, false, 0.0);
  CameraSet all = RenderSet(scene, {0, 0, 0}, true);
  CameraSet five = all;
  five.cameras.erase(five.cameras.begin() + 3);  // CAM_BACK
  auto mapper = CreateMapper(ShippedMapperOptions());
  VectorMap m_all, m_five;
  MapReport r_all, r_five;
  ASSERT_TRUE(mapper->Map(all, &m_all, &r_all));
  mapper->Reset();
  ASSERT_TRUE(mapper->Map(five, &m_five, &r_five));
  EXPECT_EQ(r_five.cameras_used, 5);
  EXPECT_EQ(m_five.input_stamps_ns.size(), 5u);
  EXPECT_LT(r_five.observed_fraction, r_all.observed_fraction - 0.05);
  // Still a map: the forward dividers are there.
  int forward = 0;
  for (const auto& e : m_five.elements)
    if (e.Label() == MapClass::kDivider && e.vertices.back().x > 20.0) ++forward;
  EXPECT_GE(forward, 2);
  EXPECT_GT(MeanBehindB(m_five), 1.5 * MeanBehindB(m_all));
}

TEST(GeometricMapper, CameraSetsMissingACameraReuseOneLookupsMemory) {
  // Each camera-to-ground lookup holds megabytes: a stream that keeps losing a different
  // camera (restarts, corrupt frames) must not make the mapper allocate one per mask.
  const GroundScene scene = StraightRoad(7.0, {-3.5, 3.5}, false, 0.0);
  const CameraSet all = RenderSet(scene, {0, 0, 0}, false);
  GeometricMapper mapper(ShippedMapperOptions());
  VectorMap map;
  MapReport rep;
  ASSERT_TRUE(mapper.Map(all, &map, &rep));
  const GroundLookup* whole = mapper.last_lookup();
  const double whole_observed = rep.observed_fraction;
  const size_t heap_after_first = HeapInUse();
  const GroundLookup* partial = nullptr;
  for (size_t gone = 0; gone < all.cameras.size(); ++gone) {
    CameraSet lacking = all;
    lacking.cameras.erase(lacking.cameras.begin() + static_cast<std::ptrdiff_t>(gone));
    ASSERT_TRUE(mapper.Map(lacking, &map, &rep));
    if (!partial) partial = mapper.last_lookup();
    EXPECT_NE(mapper.last_lookup(), whole);
    EXPECT_EQ(mapper.last_lookup(), partial) << "after losing camera " << gone;
    // Rebuilt for this set: the lost camera's ground is not seen.
    EXPECT_LT(rep.observed_fraction, whole_observed) << "after losing camera " << gone;
    EXPECT_EQ(mapper.last_lookup()->cells().size(), whole->cells().size());
  }
  ASSERT_TRUE(mapper.Map(all, &map, &rep));
  EXPECT_EQ(mapper.last_lookup(), whole);  // the whole rig's was kept, not rebuilt
  EXPECT_DOUBLE_EQ(rep.observed_fraction, whole_observed);
  // The partial sets took no lookup's worth of new memory (one is ~6.5 MB).
  EXPECT_LT(HeapInUse(), heap_after_first + (2u << 20));
}

TEST(GeometricMapper, CorruptJpegIsCountedAndSkipped) {
  const GroundScene scene = StraightRoad(7.0, {-3.5, 3.5}, false, 0.0);
  CameraSet set = RenderSet(scene, {0, 0, 0}, true);
  set.cameras[1].jpeg.resize(set.cameras[1].jpeg.size() / 2);  // truncated
  set.cameras[2].jpeg.assign(5000, 0x42);                      // not a JPEG
  auto mapper = CreateMapper(ShippedMapperOptions());
  VectorMap map;
  MapReport rep;
  ASSERT_TRUE(mapper->Map(set, &map, &rep));
  EXPECT_EQ(rep.cameras_rejected, 2);
  EXPECT_EQ(rep.cameras_used, 4);
  ASSERT_EQ(rep.rejected_reasons.size(), 2u);
  EXPECT_NE(rep.rejected_reasons[0].find("CAM_FRONT_RIGHT"), std::string::npos);
  // Nothing usable at all: no map, no crash.
  CameraSet bad = set;
  for (auto& c : bad.cameras) c.jpeg.assign(10, 0);
  EXPECT_FALSE(mapper->Map(bad, &map, &rep));
  EXPECT_TRUE(map.elements.empty());
  EXPECT_EQ(rep.cameras_rejected, 6);
}

TEST(GeometricMapper, StaticSceneSeenOverSeveralFramesLowersB) {
  const GroundScene scene = StraightRoad(7.0, {-3.5, 3.5}, false, 0.0);
  const CameraSet set = RenderSet(scene, {0, 0, 0}, false);
  // Lateral b of the two painted dividers (y = +-3.5 m), on their well-seen stretch.
  auto mean_divider_b = [](const VectorMap& m) {
    double s = 0;
    int n = 0;
    for (const auto& e : m.elements)
      if (e.Label() == MapClass::kDivider)
        for (const auto& v : e.vertices)
          if (std::abs(std::abs(v.y) - 3.5) < 0.3 && std::abs(v.x) < 20.0) s += v.b_y, ++n;
    return n ? s / n : 0.0;
  };
  for (bool streaming : {true, false}) {
    MapperOptions o = ShippedMapperOptions();
    o.streaming.enabled = streaming;
    // The fusion's mechanics: the shipped across-line b of these near
    // dividers (~0.012 m before its 0.045 m floor) is below the memory's
    // per-frame process noise (0.05 m), where fusing cannot lower it.
    o.uncertainty.min_b_m = 1e-3;
    o.streaming.process_noise_m = 1e-3;
    auto mapper = CreateMapper(o);
    VectorMap map;
    MapReport rep;
    ASSERT_TRUE(mapper->Map(set, &map, &rep));
    const double first = mean_divider_b(map);
    ASSERT_GT(first, 0);
    for (int k = 0; k < 4; ++k) ASSERT_TRUE(mapper->Map(set, &map, &rep));
    const double later = mean_divider_b(map);
    if (streaming)  // frames' errors correlate (0.5): repeated views lower b only partly
      EXPECT_LT(later, 0.95 * first);
    else
      EXPECT_NEAR(later, first, 1e-9);
  }
}

TEST(GeometricMapper, WithoutAnEgoPoseTheMapIsTheFramesAlone) {
  // The ego moved 1.2 m but its pose is unknown: nothing remembered is fused.
  const GroundScene scene = StraightRoad(7.0, {-3.5, 0.0, 3.5}, true, 12.0);
  const CameraSet first = RenderSet(scene, {0, 0, 0}, false);
  CameraSet second = RenderSet(scene, {1.2, 0, 0}, false);
  second.stamp_ns += 100'000'000;
  for (auto& f : second.cameras) f.stamp_ns += 100'000'000;
  second.has_ego_pose = false;
  auto remembering = CreateMapper(ShippedMapperOptions());
  auto fresh = CreateMapper(ShippedMapperOptions());
  VectorMap before, after, alone;
  ASSERT_TRUE(remembering->Map(first, &before, nullptr));
  ASSERT_TRUE(remembering->Map(second, &after, nullptr));
  ASSERT_TRUE(fresh->Map(second, &alone, nullptr));
  ASSERT_EQ(after.elements.size(), alone.elements.size());
  for (size_t i = 0; i < after.elements.size(); ++i) {
    EXPECT_DOUBLE_EQ(after.elements[i].score, alone.elements[i].score);
    ASSERT_EQ(after.elements[i].vertices.size(), alone.elements[i].vertices.size());
    for (size_t k = 0; k < after.elements[i].vertices.size(); ++k)
      EXPECT_DOUBLE_EQ(after.elements[i].vertices[k].b_y, alone.elements[i].vertices[k].b_y);
  }
  // With the pose known, the same second frame is fused with the first.
  second.has_ego_pose = true;
  auto fused = CreateMapper(ShippedMapperOptions());
  ASSERT_TRUE(fused->Map(first, &before, nullptr));
  ASSERT_TRUE(fused->Map(second, &after, nullptr));
  bool differs = after.elements.size() != alone.elements.size();
  for (size_t i = 0; !differs && i < after.elements.size(); ++i)
    differs = after.elements[i].score != alone.elements[i].score;
  EXPECT_TRUE(differs);
}

// A car parked on the road: its sill, lit, is a bright line on the asphalt as
// the BEV sees it. With its tracked box masked it makes no divider; the
// painted lane line beside it is still found.
TEST(GeometricMapper, ATrackedBoxMakesNoLinesWhereItStands) {
  GroundScene scene = StraightRoad(7.0, {3.5}, false, 0.0);
  scene.polygons.push_back(Stripe({14.0, -4.5}, {1.0, 0.0}, 4.0, 0.2, 235));
  CameraSet set = RenderSet(scene, {0, 0, 0}, true);
  AgentState car;
  car.x_m = 14.0;
  car.y_m = -4.2;
  car.length_m = 4.6;
  car.width_m = 1.9;
  car.height_m = 1.5;
  set.tracked_objects = {car};
  auto lines_near = [](const VectorMap& m, double y) {
    double d;
    return Nearest(m, MapClass::kDivider, y, &d) != nullptr && d < 0.5;
  };
  for (bool mask : {false, true}) {
    MapperOptions o = ShippedMapperOptions();
    o.bev.object_mask = mask;
    auto mapper = CreateMapper(o);
    VectorMap map;
    MapReport rep;
    ASSERT_TRUE(mapper->Map(set, &map, &rep));
    EXPECT_EQ(rep.objects_masked, mask ? 1 : 0);
    EXPECT_EQ(lines_near(map, -4.5), !mask) << "object mask " << mask;
    EXPECT_TRUE(lines_near(map, 3.5)) << "object mask " << mask;
  }
}

TEST(GeometricMapper, TheRearCamerasViewOfItsOwnBootLidIsNotTakenForGround) {
  // The boot lid fills the bottom of the rear camera (as in nuScenes). Taken for ground it
  // is a bright band just behind the ego that moves with it: on real frames a line across
  // the road, and, remembered frame after frame, a ladder of bands read as a crossing.
  const GroundScene scene = StraightRoad(7.0, {-3.5, 3.5}, false, 0.0);
  CameraSet set = RenderSet(scene, {0, 0, 0}, false);
  for (CameraFrame& f : set.cameras) {
    if (f.calibration.channel != "CAM_BACK") continue;
    // Its edge 10 % of the height high at the centre, a third of that at the sides.
    for (int u = 0; u < f.image.cols; ++u) {
      const double across = 2.0 * (u + 0.5) / f.image.cols - 1.0;
      const int top = static_cast<int>(f.image.rows * (1.0 - 0.1 * (1.0 - across * across / 1.5)));
      f.image.col(u).rowRange(top, f.image.rows).setTo(cv::Scalar::all(215));
    }
  }
  // The brightest ground just behind the ego, between its lane's lines.
  auto brightest_behind = [](const GeometricMapper& m) {
    const BevImage& bev = m.last_bev();
    const BevGrid& grid = m.last_lookup()->grid();
    int brightest = 0;
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) {
        const Eigen::Vector2d p = grid.CellCentre(r, c);
        if (p.x() < -8.0 || p.x() > 0.0 || std::abs(p.y()) > 2.5) continue;
        if (bev.observed.at<uint8_t>(r, c))
          brightest = std::max<int>(brightest, bev.gray.at<uint8_t>(r, c));
      }
    return brightest;
  };
  for (bool mask : {false, true}) {
    MapperOptions o = ShippedMapperOptions();
    if (!mask) o.bev.own_body.clear();
    GeometricMapper mapper(o);
    VectorMap map;
    ASSERT_TRUE(mapper.Map(set, &map, nullptr));
    if (mask) {
      EXPECT_LT(brightest_behind(mapper), 150);  // asphalt only
    } else {
      EXPECT_GT(brightest_behind(mapper), 200) << "the control: unmasked, the lid is ground";
    }
    double d = 0.0;  // the road's own lines are still found either way
    EXPECT_NE(Nearest(map, MapClass::kDivider, 3.5, &d), nullptr);
    EXPECT_LT(d, 0.5) << "own-body mask " << mask;
  }
}

}  // namespace
}  // namespace mapunc::mapping
