// Samples of every IDL type filled to their bounds (full sequences, strings of
// maximum length) with values that differ field by field, for round-trip tests.
#pragma once

#include <string>

#include "dds/msg_types.hpp"

namespace mapunc::dds::testing {

inline std::string MaxString(size_t bound, char first) {
  std::string s;
  for (size_t i = 0; i < bound; ++i) s.push_back(static_cast<char>(first + i % 26));
  return s;
}

inline msg::MessageHeader FullHeader(int64_t base) {
  msg::MessageHeader h;
  h.stamp_ns(base);
  h.publish_time_ns(base + 7);
  h.seq(static_cast<uint32_t>(base % 100000) + 3);
  h.frame_id(MaxString(32, 'a'));
  h.producer(MaxString(32, 'A'));
  for (int i = 0; i < 16; ++i) h.input_stamps_ns().push_back(base - 1000 * i);
  return h;
}

inline msg::Vector3 Vec(double x) {
  msg::Vector3 v;
  v.x(x);
  v.y(-x * 2.0);
  v.z(x + 0.125);
  return v;
}

inline msg::Pose FullPose(double x) {
  msg::Pose p;
  p.position_m(Vec(x));
  p.orientation().w(0.5);
  p.orientation().x(0.5 + x * 1e-3);
  p.orientation().y(-0.5);
  p.orientation().z(0.25);
  return p;
}

inline msg::CameraCalibration FullCalibration(int i) {
  msg::CameraCalibration c;
  c.camera_id(MaxString(32, static_cast<char>('a' + i % 20)));
  c.width_px(1600 + i);
  c.height_px(900 + i);
  c.fx_px(1266.4 + i);
  c.fy_px(1266.5 + i);
  c.cx_px(816.2 - i);
  c.cy_px(491.5 - i);
  c.sensor_to_ego(FullPose(1.5 + i));
  return c;
}

inline msg::CameraRig FullRig() {
  msg::CameraRig r;
  r.header(FullHeader(1000));
  for (int i = 0; i < 12; ++i) r.cameras().push_back(FullCalibration(i));
  return r;
}

inline msg::CameraImage FullImage() {
  msg::CameraImage im;
  im.header(FullHeader(2000));
  im.camera_id(MaxString(32, 'c'));
  im.encoding(MaxString(16, 'e'));
  im.width_px(1600);
  im.height_px(900);
  im.data().resize(4320000);
  for (size_t i = 0; i < im.data().size(); ++i) im.data()[i] = static_cast<uint8_t>(i * 31 + 7);
  return im;
}

inline msg::EgoState FullEgo() {
  msg::EgoState e;
  e.header(FullHeader(3000));
  e.pose_global(FullPose(100.0));
  e.velocity_mps(Vec(5.0));
  e.yaw_rate_rps(0.3);
  e.acceleration_mps2(Vec(-0.7));
  return e;
}

inline msg::TrackedObject FullObject(int i) {
  msg::TrackedObject o;
  o.track_id(1000 + i);
  o.object_class(static_cast<msg::ObjectClass>(i % 4));
  o.position_m(Vec(i * 0.5));
  o.yaw_rad(0.001 * i);
  o.velocity_mps(Vec(1.0 + i));
  o.size_m(Vec(4.5));
  o.existence_probability(0.5f + 0.0004f * i);
  return o;
}

inline msg::TrackedObjects FullTracks() {
  msg::TrackedObjects t;
  t.header(FullHeader(4000));
  for (int i = 0; i < 1024; ++i) t.objects().push_back(FullObject(i));
  return t;
}

inline msg::MapElement FullElement(int i) {
  msg::MapElement e;
  e.element_id(i);
  for (int c = 0; c < 8; ++c) e.class_probabilities().push_back(0.125f + 0.001f * c);
  e.score(0.9f - 0.001f * i);
  e.closed(i % 2 == 0);
  for (int v = 0; v < 100; ++v) {
    msg::MapVertex vx;
    vx.x_m(i + 0.25f * v);
    vx.y_m(-i + 0.5f * v);
    vx.b_x_m(0.01f * v);
    vx.b_y_m(0.02f * v + 0.001f * i);
    e.vertices().push_back(vx);
  }
  return e;
}

inline msg::ProbVectorMap FullMap() {
  msg::ProbVectorMap m;
  m.header(FullHeader(5000));
  m.ego_pose(FullPose(42.0));
  m.range_x_m(60.0f);
  m.range_y_m(30.0f);
  for (int i = 0; i < 8; ++i) m.class_names().push_back(MaxString(32, static_cast<char>('a' + i)));
  for (int i = 0; i < 256; ++i) m.elements().push_back(FullElement(i));
  m.valid(true);
  return m;
}

inline msg::TrajectoryMode FullMode(int i) {
  msg::TrajectoryMode mode;
  mode.probability(0.1f + 0.0001f * i);
  for (int k = 0; k < 80; ++k) {
    msg::TrajectoryPoint p;
    p.x_m(i + k * 0.5f);
    p.y_m(i - k * 0.25f);
    p.b_x_m(0.1f + 0.01f * k);
    p.b_y_m(0.2f + 0.01f * k);
    mode.points().push_back(p);
  }
  return mode;
}

inline msg::PredictedTrajectories FullPredictions() {
  msg::PredictedTrajectories p;
  p.header(FullHeader(6000));
  p.step_ns(100'000'000);
  p.map_used(true);
  p.map_uncertainty_used(true);
  const msg::TrajectoryMode mode = FullMode(1);
  for (int a = 0; a < 1024; ++a) {
    msg::AgentPrediction ap;
    ap.track_id(a);
    ap.object_class(static_cast<msg::ObjectClass>(a % 4));
    for (int m = 0; m < 10; ++m) {
      ap.modes().push_back(mode);
      ap.modes().back().probability(0.1f + 0.001f * m + 1e-6f * a);
    }
    p.agents().push_back(std::move(ap));
  }
  return p;
}

inline msg::InputRate FullInputRate(int i) {
  msg::InputRate r;
  r.topic(MaxString(64, 't'));
  r.rate_hz(10.0f + i);
  r.received(1000 + i);
  r.deadline_misses(3 + i);
  r.samples_lost(2 + i);
  r.rejected(1 + i);
  return r;
}

inline msg::ServiceHealth FullHealth() {
  msg::ServiceHealth h;
  h.header(FullHeader(7000));
  h.service(MaxString(32, 's'));
  h.state(msg::HealthState::HEALTH_DEGRADED);
  for (int i = 0; i < 16; ++i) h.inputs().push_back(FullInputRate(i));
  h.outputs_published(12345);
  h.deadline_misses(17);
  h.latency_p50_ms(12.5f);
  h.latency_p99_ms(48.25f);
  h.last_error(MaxString(256, 'E'));
  return h;
}

}  // namespace mapunc::dds::testing
