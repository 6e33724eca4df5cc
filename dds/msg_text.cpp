#include "dds/msg_text.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <string>

namespace mapunc::dds {
namespace {

// Sequences longer than this are shown by their first kHead entries, their last and their
// size ({size, first, last}), so a 100-vertex line stays one screen; still valid YAML.
constexpr size_t kShowAll = 8;
constexpr size_t kHead = 3;

YAML::Node Flow(YAML::Node n) {
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

// Floats as the shortest text that reads back to the same float (yaml-cpp would print 17
// digits of the double).
YAML::Node Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.7g", v);
  return YAML::Node(std::string(buf));
}

template <class Seq, class F>
YAML::Node List(const Seq& seq, F item) {
  const size_t n = seq.size();
  YAML::Node out(YAML::NodeType::Sequence);
  if (n <= kShowAll) {
    for (size_t i = 0; i < n; ++i) out.push_back(item(seq[i]));
    return Flow(out);
  }
  for (size_t i = 0; i < kHead; ++i) out.push_back(item(seq[i]));
  YAML::Node elided;
  elided["size"] = n;
  elided["first"] = Flow(out);
  elided["last"] = item(seq[n - 1]);
  return Flow(elided);
}

YAML::Node Header(const msg::MessageHeader& h) {
  YAML::Node n;
  n["stamp_ns"] = h.stamp_ns();
  n["publish_time_ns"] = h.publish_time_ns();
  n["seq"] = h.seq();
  n["frame_id"] = std::string(h.frame_id().c_str());
  n["producer"] = std::string(h.producer().c_str());
  n["input_stamps_ns"] = List(h.input_stamps_ns(), [](int64_t v) { return YAML::Node(v); });
  return n;
}

YAML::Node Vec(const msg::Vector3& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.push_back(Num(v.x()));
  n.push_back(Num(v.y()));
  n.push_back(Num(v.z()));
  return Flow(n);
}

YAML::Node Pose(const msg::Pose& p) {
  const auto& q = p.orientation();
  YAML::Node quat(YAML::NodeType::Sequence);
  for (double c : {q.w(), q.x(), q.y(), q.z()}) quat.push_back(Num(c));
  YAML::Node n;
  n["position_m"] = Vec(p.position_m());
  n["orientation_wxyz"] = Flow(quat);
  return Flow(n);
}

template <class P>
YAML::Node Laplace(const P& p) {
  YAML::Node n;
  n["x_m"] = Num(p.x_m());
  n["y_m"] = Num(p.y_m());
  n["b_x_m"] = Num(p.b_x_m());
  n["b_y_m"] = Num(p.b_y_m());
  return Flow(n);
}

const char* ClassName(msg::ObjectClass c) {
  switch (c) {
    case msg::OBJECT_VEHICLE:
      return "vehicle";
    case msg::OBJECT_PEDESTRIAN:
      return "pedestrian";
    case msg::OBJECT_CYCLIST:
      return "cyclist";
    case msg::OBJECT_OTHER:
      return "other";
  }
  return "unknown";
}

std::string Emit(const YAML::Node& n) {
  YAML::Emitter out;
  out << n;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

std::string ToText(const msg::CameraRig& m) {
  YAML::Node n;
  n["header"] = Header(m.header());
  n["cameras"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& c : m.cameras()) {
    YAML::Node cam;
    cam["camera_id"] = std::string(c.camera_id().c_str());
    cam["width_px"] = c.width_px();
    cam["height_px"] = c.height_px();
    cam["fx_px"] = Num(c.fx_px());
    cam["fy_px"] = Num(c.fy_px());
    cam["cx_px"] = Num(c.cx_px());
    cam["cy_px"] = Num(c.cy_px());
    cam["sensor_to_ego"] = Pose(c.sensor_to_ego());
    n["cameras"].push_back(cam);
  }
  return Emit(n);
}

std::string ToText(const msg::CameraImage& m) {
  YAML::Node n;
  n["header"] = Header(m.header());
  n["camera_id"] = std::string(m.camera_id().c_str());
  n["encoding"] = std::string(m.encoding().c_str());
  n["width_px"] = m.width_px();
  n["height_px"] = m.height_px();
  // Pixels are not text: their size and first bytes (a JPEG starts ff d8).
  YAML::Node data;
  data["size_bytes"] = m.data().size();
  std::string first;
  char buf[4];
  for (size_t i = 0; i < std::min<size_t>(8, m.data().size()); ++i) {
    std::snprintf(buf, sizeof(buf), "%s%02x", i ? " " : "", m.data()[i]);
    first += buf;
  }
  data["first_bytes"] = first;
  n["data"] = Flow(data);
  return Emit(n);
}

std::string ToText(const msg::EgoState& m) {
  YAML::Node n;
  n["header"] = Header(m.header());
  n["pose_global"] = Pose(m.pose_global());
  n["velocity_mps"] = Vec(m.velocity_mps());
  n["yaw_rate_rps"] = Num(m.yaw_rate_rps());
  n["acceleration_mps2"] = Vec(m.acceleration_mps2());
  return Emit(n);
}

std::string ToText(const msg::TrackedObjects& m) {
  YAML::Node n;
  n["header"] = Header(m.header());
  n["objects"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& o : m.objects()) {
    YAML::Node t;
    t["track_id"] = o.track_id();
    t["class"] = ClassName(o.object_class());
    t["position_m"] = Vec(o.position_m());
    t["yaw_rad"] = Num(o.yaw_rad());
    t["velocity_mps"] = Vec(o.velocity_mps());
    t["size_m"] = Vec(o.size_m());
    t["existence_probability"] = Num(o.existence_probability());
    n["objects"].push_back(Flow(t));
  }
  return Emit(n);
}

std::string ToText(const msg::ProbVectorMap& m) {
  YAML::Node n;
  n["header"] = Header(m.header());
  n["ego_pose"] = Pose(m.ego_pose());
  n["range_x_m"] = Num(m.range_x_m());
  n["range_y_m"] = Num(m.range_y_m());
  n["class_names"] =
      List(m.class_names(), [](const auto& s) { return YAML::Node(std::string(s.c_str())); });
  n["valid"] = static_cast<bool>(m.valid());
  n["elements"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& e : m.elements()) {
    YAML::Node el;
    el["element_id"] = e.element_id();
    el["class_probabilities"] = List(e.class_probabilities(), [](float p) { return Num(p); });
    el["score"] = Num(e.score());
    el["closed"] = static_cast<bool>(e.closed());
    el["vertices"] = List(e.vertices(), [](const msg::MapVertex& v) { return Laplace(v); });
    n["elements"].push_back(el);
  }
  return Emit(n);
}

std::string ToText(const msg::PredictedTrajectories& m) {
  YAML::Node n;
  n["header"] = Header(m.header());
  n["step_ns"] = m.step_ns();
  n["map_used"] = static_cast<bool>(m.map_used());
  n["map_uncertainty_used"] = static_cast<bool>(m.map_uncertainty_used());
  n["agents"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& a : m.agents()) {
    YAML::Node agent;
    agent["track_id"] = a.track_id();
    agent["class"] = ClassName(a.object_class());
    agent["modes"] = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& mode : a.modes()) {
      YAML::Node md;
      md["probability"] = Num(mode.probability());
      md["points"] = List(mode.points(), [](const msg::TrajectoryPoint& p) { return Laplace(p); });
      agent["modes"].push_back(md);
    }
    n["agents"].push_back(agent);
  }
  return Emit(n);
}

std::string ToText(const msg::ServiceHealth& m) {
  YAML::Node n;
  n["header"] = Header(m.header());
  n["service"] = std::string(m.service().c_str());
  n["state"] = HealthStateName(m.state());
  n["inputs"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& in : m.inputs()) {
    YAML::Node i;
    i["topic"] = std::string(in.topic().c_str());
    i["rate_hz"] = Num(in.rate_hz());
    i["received"] = in.received();
    i["deadline_misses"] = in.deadline_misses();
    i["samples_lost"] = in.samples_lost();
    i["rejected"] = in.rejected();
    YAML::Node reasons(YAML::NodeType::Map);
    for (const auto& r : in.rejected_by_reason())
      reasons[std::string(r.reason().c_str())] = r.count();
    i["rejected_by_reason"] = Flow(reasons);
    n["inputs"].push_back(Flow(i));
  }
  n["outputs_published"] = m.outputs_published();
  n["deadline_misses"] = m.deadline_misses();
  YAML::Node latency;
  latency["p50"] = Num(m.latency_p50_ms());
  latency["p99"] = Num(m.latency_p99_ms());
  n["latency_ms"] = Flow(latency);
  n["last_error"] = std::string(m.last_error().c_str());
  return Emit(n);
}

const char* HealthStateName(msg::HealthState s) {
  switch (s) {
    case msg::HEALTH_OK:
      return "OK";
    case msg::HEALTH_DEGRADED:
      return "DEGRADED";
    case msg::HEALTH_ERROR:
      return "ERROR";
  }
  return "unknown";
}

}  // namespace mapunc::dds
