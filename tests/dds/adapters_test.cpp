// IDL <-> core conversions: values survive the round trip, and every kind of
// bad field is rejected with its name in the message.
#include "dds/adapters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mapunc::dds {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

VectorMap SampleMap() {
  VectorMap m;
  m.stamp_ns = 1'600'000'000'123'000'000;
  m.input_stamps_ns = {m.stamp_ns - 10, m.stamp_ns - 20};
  m.ego_pose = {12.5, -3.25, 0.75};
  m.producer = "mapper";
  for (uint32_t i = 0; i < 3; ++i) {
    MapElement e;
    e.id = 40 + i;
    e.class_probs = {0.1, 0.2, 0.3, 0.4};
    e.score = 0.8 - 0.1 * i;
    e.closed = (i == 1);
    for (int v = 0; v < 20; ++v)
      e.vertices.push_back({1.0 * v, -0.5 * v, 0.125, 0.25 + 0.0625 * i});
    m.elements.push_back(e);
  }
  return m;
}

TEST(AdaptersTest, MapRoundTripKeepsEveryField) {
  const VectorMap in = SampleMap();
  msg::ProbVectorMap wire;
  ASSERT_TRUE(ToMsg(in, true, &wire).ok());
  EXPECT_EQ(std::string(wire.header().frame_id().c_str()), "ego");
  ASSERT_EQ(wire.class_names().size(), 4u);
  EXPECT_EQ(std::string(wire.class_names()[1].c_str()), "ped_crossing");
  VectorMap out;
  bool valid = false;
  const Status s = FromMsg(wire, &out, &valid);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_TRUE(valid);
  EXPECT_EQ(out.stamp_ns, in.stamp_ns);
  EXPECT_EQ(out.input_stamps_ns, in.input_stamps_ns);
  EXPECT_EQ(out.producer, "mapper");
  EXPECT_NEAR(out.ego_pose.x, 12.5, 1e-9);
  EXPECT_NEAR(out.ego_pose.y, -3.25, 1e-9);
  EXPECT_NEAR(out.ego_pose.yaw, 0.75, 1e-9);
  EXPECT_FLOAT_EQ(out.range_x_m, 60.0);
  ASSERT_EQ(out.elements.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(out.elements[i].id, in.elements[i].id);
    EXPECT_EQ(out.elements[i].closed, in.elements[i].closed);
    EXPECT_NEAR(out.elements[i].score, in.elements[i].score, 1e-6);
    for (int c = 0; c < kNumMapClasses; ++c)
      EXPECT_NEAR(out.elements[i].class_probs[c], in.elements[i].class_probs[c], 1e-6);
    ASSERT_EQ(out.elements[i].vertices.size(), 20u);
    EXPECT_NEAR(out.elements[i].vertices[7].x, 7.0, 1e-6);
    EXPECT_NEAR(out.elements[i].vertices[7].y, -3.5, 1e-6);
    EXPECT_NEAR(out.elements[i].vertices[7].b_y, in.elements[i].vertices[7].b_y, 1e-6);
  }
}

TEST(AdaptersTest, MapClassesAreMatchedByName) {
  msg::ProbVectorMap wire;
  ASSERT_TRUE(ToMsg(SampleMap(), true, &wire).ok());
  // Another producer lists the classes in a different order.
  wire.class_names({"centerline", "divider", "boundary", "ped_crossing"});
  wire.elements()[0].class_probabilities({0.4f, 0.1f, 0.3f, 0.2f});
  VectorMap out;
  ASSERT_TRUE(FromMsg(wire, &out).ok());
  EXPECT_NEAR(out.elements[0].class_probs[static_cast<int>(MapClass::kCenterline)], 0.4, 1e-6);
  EXPECT_NEAR(out.elements[0].class_probs[static_cast<int>(MapClass::kDivider)], 0.1, 1e-6);
  EXPECT_EQ(out.elements[0].Label(), MapClass::kCenterline);

  wire.class_names()[2] = "lane";
  const Status s = FromMsg(wire, &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("class_names[2]"), std::string::npos) << s.error();
}

// Applies `corrupt` to a valid wire map and expects FromMsg to name `field`.
template <class F>
void ExpectMapRejected(F corrupt, const std::string& field) {
  msg::ProbVectorMap wire;
  ASSERT_TRUE(ToMsg(SampleMap(), true, &wire).ok());
  corrupt(wire);
  VectorMap out;
  out.producer = "untouched";
  const Status s = FromMsg(wire, &out);
  ASSERT_FALSE(s.ok()) << "accepted a map with bad " << field;
  EXPECT_NE(s.error().find(field), std::string::npos) << s.error();
  EXPECT_EQ(out.producer, "untouched") << "output written despite the error";
}

TEST(AdaptersTest, BadMapFieldsAreRejectedByName) {
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.elements()[2].vertices()[5].x_m(NAN); },
                    "elements[2].vertices[5].x_m");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.elements()[1].vertices()[0].b_y_m(INFINITY); },
                    "elements[1].vertices[0].b_y_m");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.elements()[0].vertices()[3].b_x_m(-0.1f); },
                    "elements[0].vertices[3].b_x_m");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.elements()[0].score(1.5f); },
                    "elements[0].score");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.elements()[1].class_probabilities()[0] = 0.9f; },
                    "elements[1].class_probabilities");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.elements()[1].class_probabilities().pop_back(); },
                    "elements[1].class_probabilities");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.elements()[2].vertices().resize(101); },
                    "elements[2].vertices");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.elements()[2].vertices().resize(1); },
                    "elements[2].vertices");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.elements().resize(257, m.elements()[0]); },
                    "elements");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.range_x_m(-1.0f); }, "range_x_m");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.ego_pose().orientation().w(0.0); },
                    "ego_pose.orientation");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.ego_pose().position_m().y(kNaN); },
                    "ego_pose.position_m.y");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.header().frame_id("global"); },
                    "header.frame_id");
  ExpectMapRejected([](msg::ProbVectorMap& m) { m.header().input_stamps_ns().resize(17); },
                    "header.input_stamps_ns");
}

TEST(AdaptersTest, MapToMsgChecksBoundsInsteadOfTruncating) {
  VectorMap m = SampleMap();
  m.producer = std::string(33, 'p');
  msg::ProbVectorMap wire;
  Status s = ToMsg(m, true, &wire);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("producer"), std::string::npos) << s.error();

  m = SampleMap();
  m.elements[1].vertices[4].b_x = kNaN;
  s = ToMsg(m, true, &wire);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("elements[1].vertices[4].b_x"), std::string::npos) << s.error();

  m = SampleMap();
  m.elements.resize(257, m.elements[0]);
  EXPECT_FALSE(ToMsg(m, true, &wire).ok());
}

std::vector<CameraCalibration> SampleRig() {
  std::vector<CameraCalibration> rig;
  for (int i = 0; i < 6; ++i) {
    CameraCalibration c;
    c.channel = kCameraChannels[i];
    c.width = 1600;
    c.height = 900;
    c.fx = c.fy = 1266.0 + i;
    c.cx = 816.0;
    c.cy = 491.0;
    c.sensor_to_ego.translation = {1.5, 0.1 * i, 1.6};
    c.sensor_to_ego.rotation = Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5);
    rig.push_back(c);
  }
  return rig;
}

TEST(AdaptersTest, CameraRigRoundTrip) {
  const auto rig = SampleRig();
  msg::CameraRig wire;
  ASSERT_TRUE(ToMsg(rig, 77, &wire).ok());
  EXPECT_EQ(wire.header().stamp_ns(), 77);
  std::vector<CameraCalibration> out;
  ASSERT_TRUE(FromMsg(wire, &out).ok());
  ASSERT_EQ(out.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(out[i].channel, rig[i].channel);
    EXPECT_EQ(out[i].width, 1600);
    EXPECT_DOUBLE_EQ(out[i].fx, rig[i].fx);
    EXPECT_TRUE(out[i].sensor_to_ego.translation.isApprox(rig[i].sensor_to_ego.translation));
    EXPECT_NEAR(out[i].sensor_to_ego.rotation.angularDistance(rig[i].sensor_to_ego.rotation), 0.0,
                1e-9);
    // The conversion keeps projection: the same ego point lands on the same pixel.
    const Eigen::Vector3d p(10.0, 1.0, 0.5);
    const auto a = rig[i].Project(p), b = out[i].Project(p);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (a) {
      EXPECT_TRUE(a->isApprox(*b, 1e-9));
    }
  }
}

TEST(AdaptersTest, BadCalibrationsAreRejectedByName) {
  msg::CameraRig wire;
  ASSERT_TRUE(ToMsg(SampleRig(), 1, &wire).ok());
  std::vector<CameraCalibration> out;
  auto expect = [&](msg::CameraRig bad, const std::string& field) {
    const Status s = FromMsg(bad, &out);
    ASSERT_FALSE(s.ok()) << field;
    EXPECT_NE(s.error().find(field), std::string::npos) << s.error();
  };
  msg::CameraRig b = wire;
  b.cameras()[3].fx_px(kNaN);
  expect(b, "cameras[3].fx_px");
  b = wire;
  b.cameras()[1].fy_px(-5.0);
  expect(b, "cameras[1].fy_px");
  b = wire;
  b.cameras()[2].width_px(0);
  expect(b, "cameras[2].width_px");
  b = wire;
  b.cameras()[4].camera_id("CAM_FRONT");
  expect(b, "cameras[4].camera_id");
  b = wire;
  b.cameras()[0].sensor_to_ego().orientation().x(kInf);
  expect(b, "cameras[0].sensor_to_ego.orientation.x");
  b = wire;
  b.cameras().resize(13, b.cameras()[0]);
  expect(b, "cameras");
}

TEST(AdaptersTest, EgoStateRoundTripAndRejection) {
  EgoState e;
  e.stamp_ns = 5;
  e.pose.translation = {100.0, 200.0, 1.0};
  e.pose.rotation = QuatFromYaw(1.2);
  e.vx_mps = 3.0;
  e.vy_mps = -1.0;
  e.yaw_rate_rps = 0.1;
  e.ax_mps2 = 0.5;
  e.ay_mps2 = -0.25;
  msg::EgoState wire;
  ASSERT_TRUE(ToMsg(e, &wire).ok());
  EXPECT_EQ(std::string(wire.header().frame_id().c_str()), "global");
  EgoState out;
  ASSERT_TRUE(FromMsg(wire, &out).ok());
  EXPECT_EQ(out.stamp_ns, 5);
  EXPECT_NEAR(YawOf(out.pose.rotation), 1.2, 1e-9);
  EXPECT_DOUBLE_EQ(out.vy_mps, -1.0);
  EXPECT_DOUBLE_EQ(out.ay_mps2, -0.25);

  wire.acceleration_mps2().y(kNaN);
  const Status s = FromMsg(wire, &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("acceleration_mps2.y"), std::string::npos) << s.error();
  e.yaw_rate_rps = kInf;
  EXPECT_FALSE(ToMsg(e, &wire).ok());
}

TEST(AdaptersTest, TracksRoundTripAndRejection) {
  TrackedObjects t;
  t.stamp_ns = 9;
  for (uint32_t i = 0; i < 4; ++i) {
    AgentState a;
    a.id = 7 + i;
    a.cls = static_cast<AgentClass>(i);
    a.x_m = 1.0 * i;
    a.y_m = 2.0;
    a.yaw_rad = 0.5;
    a.vx_mps = 1.5;
    a.length_m = 4.0;
    a.width_m = 1.8;
    a.height_m = 1.5;
    a.existence_prob = 0.9;
    t.agents.push_back(a);
  }
  msg::TrackedObjects wire;
  ASSERT_TRUE(ToMsg(t, &wire).ok());
  TrackedObjects out;
  ASSERT_TRUE(FromMsg(wire, &out).ok());
  ASSERT_EQ(out.agents.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(out.agents[i].id, t.agents[i].id);
    EXPECT_EQ(out.agents[i].cls, t.agents[i].cls);
    EXPECT_DOUBLE_EQ(out.agents[i].length_m, 4.0);
    EXPECT_NEAR(out.agents[i].existence_prob, 0.9, 1e-6);
  }
  auto bad = wire;
  bad.objects()[2].existence_probability(1.5f);
  Status s = FromMsg(bad, &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("objects[2].existence_probability"), std::string::npos) << s.error();
  bad = wire;
  bad.objects()[1].object_class(static_cast<msg::ObjectClass>(9));
  s = FromMsg(bad, &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("objects[1].object_class"), std::string::npos) << s.error();
  bad = wire;
  bad.objects()[3].size_m().y(-1.0);
  EXPECT_FALSE(FromMsg(bad, &out).ok());
  bad = wire;
  bad.objects().resize(1025);
  EXPECT_FALSE(FromMsg(bad, &out).ok());
  // Finite but meaningless: a track at x = 1e300 would give predictions that
  // are not finite once they are floats on the wire.
  bad = wire;
  bad.objects()[0].position_m().x(1e300);
  s = FromMsg(bad, &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("objects[0].position_m.x: is implausibly large"), std::string::npos)
      << s.error();
  t.agents[0].vy_mps = kNaN;
  s = ToMsg(t, &wire);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("agents[0].vy_mps"), std::string::npos) << s.error();
}

PredictionSet SamplePredictions() {
  PredictionSet p;
  p.stamp_ns = 1000;
  p.map_stamp_ns = 900;
  p.tracks_stamp_ns = 1000;
  p.step_s = 0.1;
  for (uint32_t a = 0; a < 3; ++a) {
    AgentPrediction ap;
    ap.agent_id = a + 1;
    ap.cls = AgentClass::kVehicle;
    for (int m = 0; m < 6; ++m) {
      TrajectoryMode mode;
      mode.probability = 1.0 / 6.0;
      for (int k = 0; k < 30; ++k) mode.steps.push_back({1.0 * k, 0.1 * m, 0.05 * k, 0.02 * k});
      ap.modes.push_back(mode);
    }
    p.agents.push_back(ap);
  }
  return p;
}

TEST(AdaptersTest, PredictionsRoundTripAndRejection) {
  const PredictionSet in = SamplePredictions();
  msg::PredictedTrajectories wire;
  ASSERT_TRUE(ToMsg(in, true, &wire).ok());
  EXPECT_EQ(wire.step_ns(), 100'000'000);
  EXPECT_TRUE(wire.map_used());
  EXPECT_TRUE(wire.map_uncertainty_used());
  ASSERT_EQ(wire.header().input_stamps_ns().size(), 2u);
  PredictionSet out;
  ASSERT_TRUE(FromMsg(wire, &out).ok());
  EXPECT_EQ(out.map_stamp_ns, 900);
  EXPECT_EQ(out.tracks_stamp_ns, 1000);
  EXPECT_DOUBLE_EQ(out.step_s, 0.1);
  ASSERT_EQ(out.agents.size(), 3u);
  ASSERT_EQ(out.agents[2].modes.size(), 6u);
  ASSERT_EQ(out.agents[2].modes[5].steps.size(), 30u);
  EXPECT_NEAR(out.agents[2].modes[5].steps[29].x, 29.0, 1e-5);
  EXPECT_NEAR(out.agents[2].modes[5].steps[29].b_x, 1.45, 1e-5);

  auto bad = wire;
  bad.agents()[1].modes()[2].points()[4].y_m(NAN);
  Status s = FromMsg(bad, &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("agents[1].modes[2].points[4].y_m"), std::string::npos) << s.error();
  bad = wire;
  bad.agents()[0].modes()[0].probability(0.9f);
  s = FromMsg(bad, &out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("agents[0].modes"), std::string::npos) << s.error();
  bad = wire;
  bad.agents()[2].modes()[1].points().resize(81);
  EXPECT_FALSE(FromMsg(bad, &out).ok());
  bad = wire;
  bad.step_ns(0);
  EXPECT_FALSE(FromMsg(bad, &out).ok());
  // What is taken in can be put out again: the step's bounds are one pair.
  for (const int64_t step : {int64_t{1}, int64_t{999'999}, int64_t{10'000'000'001}}) {
    bad.step_ns(step);
    EXPECT_FALSE(FromMsg(bad, &out).ok()) << step << " ns accepted";
  }
  for (const int64_t step : {int64_t{1'000'000}, int64_t{10'000'000'000}}) {
    bad.step_ns(step);
    ASSERT_TRUE(FromMsg(bad, &out).ok()) << step << " ns refused";
    msg::PredictedTrajectories again;
    EXPECT_TRUE(ToMsg(out, true, &again).ok()) << step << " ns taken in, not put out";
    EXPECT_EQ(again.step_ns(), step);
  }

  PredictionSet no_map = in;
  no_map.map_stamp_ns = 0;
  ASSERT_TRUE(ToMsg(no_map, true, &wire).ok());
  EXPECT_FALSE(wire.map_used());
  EXPECT_FALSE(wire.map_uncertainty_used()) << "no map, so no map uncertainty either";
}

}  // namespace
}  // namespace mapunc::dds
