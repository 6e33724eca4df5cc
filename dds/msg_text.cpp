#include "dds/msg_text.hpp"

#include <cstdio>
#include <sstream>

namespace mapunc::dds {
namespace {

// Sequences longer than this show their first kHead and last entry only.
constexpr size_t kShowAll = 8;
constexpr size_t kHead = 3;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

template <class Seq, class F>
std::string List(const Seq& seq, F item) {
  std::ostringstream os;
  os << "[";
  const size_t n = seq.size();
  for (size_t i = 0; i < n; ++i) {
    if (n > kShowAll && i == kHead) {
      os << ", ... (" << n << " in all)";
      i = n - 1;
    }
    if (i > 0) os << ", ";
    os << item(seq[i]);
  }
  os << "]";
  return os.str();
}

std::string Header(const msg::MessageHeader& h) {
  std::ostringstream os;
  os << "header:\n  stamp_ns: " << h.stamp_ns() << "\n  publish_time_ns: " << h.publish_time_ns()
     << "\n  seq: " << h.seq() << "\n  frame_id: \"" << h.frame_id().c_str() << "\"\n  producer: \""
     << h.producer().c_str() << "\"\n  input_stamps_ns: "
     << List(h.input_stamps_ns(), [](int64_t v) { return std::to_string(v); }) << "\n";
  return os.str();
}

std::string Vec(const msg::Vector3& v) {
  return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]";
}

std::string Pose(const msg::Pose& p) {
  const auto& q = p.orientation();
  return "{position_m: " + Vec(p.position_m()) + ", orientation_wxyz: [" + Num(q.w()) + ", " +
         Num(q.x()) + ", " + Num(q.y()) + ", " + Num(q.z()) + "]}";
}

template <class P>
std::string Laplace(const P& p) {
  return "(" + Num(p.x_m()) + ", " + Num(p.y_m()) + " | b " + Num(p.b_x_m()) + ", " +
         Num(p.b_y_m()) + ")";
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

}  // namespace

std::string ToText(const msg::CameraRig& m) {
  std::ostringstream os;
  os << Header(m.header()) << "cameras: " << m.cameras().size() << "\n";
  for (const auto& c : m.cameras())
    os << "  - camera_id: " << c.camera_id().c_str() << "\n    size_px: " << c.width_px() << "x"
       << c.height_px() << "\n    f_px: [" << Num(c.fx_px()) << ", " << Num(c.fy_px())
       << "]\n    c_px: [" << Num(c.cx_px()) << ", " << Num(c.cy_px())
       << "]\n    sensor_to_ego: " << Pose(c.sensor_to_ego()) << "\n";
  return os.str();
}

std::string ToText(const msg::CameraImage& m) {
  std::ostringstream os;
  os << Header(m.header()) << "camera_id: " << m.camera_id().c_str()
     << "\nencoding: " << m.encoding().c_str() << "\nsize_px: " << m.width_px() << "x"
     << m.height_px() << "\ndata: <" << m.data().size() << " bytes";
  if (!m.data().empty()) {
    os << ", first:";
    char buf[8];
    for (size_t i = 0; i < std::min<size_t>(8, m.data().size()); ++i) {
      std::snprintf(buf, sizeof(buf), " %02x", m.data()[i]);
      os << buf;
    }
  }
  os << ">\n";
  return os.str();
}

std::string ToText(const msg::EgoState& m) {
  std::ostringstream os;
  os << Header(m.header()) << "pose_global: " << Pose(m.pose_global())
     << "\nvelocity_mps: " << Vec(m.velocity_mps()) << "\nyaw_rate_rps: " << Num(m.yaw_rate_rps())
     << "\nacceleration_mps2: " << Vec(m.acceleration_mps2()) << "\n";
  return os.str();
}

std::string ToText(const msg::TrackedObjects& m) {
  std::ostringstream os;
  os << Header(m.header()) << "objects: " << m.objects().size() << "\n";
  for (const auto& o : m.objects())
    os << "  - {track_id: " << o.track_id() << ", class: " << ClassName(o.object_class())
       << ", position_m: " << Vec(o.position_m()) << ", yaw_rad: " << Num(o.yaw_rad())
       << ", velocity_mps: " << Vec(o.velocity_mps()) << ", size_m: " << Vec(o.size_m())
       << ", existence: " << Num(o.existence_probability()) << "}\n";
  return os.str();
}

std::string ToText(const msg::ProbVectorMap& m) {
  std::ostringstream os;
  os << Header(m.header()) << "ego_pose: " << Pose(m.ego_pose()) << "\nrange_m: ["
     << Num(m.range_x_m()) << ", " << Num(m.range_y_m()) << "]\nclass_names: "
     << List(m.class_names(), [](const auto& s) { return std::string(s.c_str()); })
     << "\nvalid: " << (m.valid() ? "true" : "false") << "\nelements: " << m.elements().size()
     << "\n";
  for (const auto& e : m.elements())
    os << "  - {element_id: " << e.element_id()
       << ", class_probabilities: " << List(e.class_probabilities(), [](float p) { return Num(p); })
       << ", score: " << Num(e.score()) << ", closed: " << (e.closed() ? "true" : "false")
       << ", vertices (x, y | b_x, b_y): "
       << List(e.vertices(), [](const msg::MapVertex& v) { return Laplace(v); }) << "}\n";
  return os.str();
}

std::string ToText(const msg::PredictedTrajectories& m) {
  std::ostringstream os;
  os << Header(m.header()) << "step_ns: " << m.step_ns()
     << "\nmap_used: " << (m.map_used() ? "true" : "false")
     << "\nmap_uncertainty_used: " << (m.map_uncertainty_used() ? "true" : "false")
     << "\nagents: " << m.agents().size() << "\n";
  for (const auto& a : m.agents()) {
    os << "  - track_id: " << a.track_id() << "\n    class: " << ClassName(a.object_class())
       << "\n    modes:\n";
    for (const auto& mode : a.modes())
      os << "      - {probability: " << Num(mode.probability()) << ", points: "
         << List(mode.points(), [](const msg::TrajectoryPoint& p) { return Laplace(p); }) << "}\n";
  }
  return os.str();
}

std::string ToText(const msg::ServiceHealth& m) {
  std::ostringstream os;
  os << Header(m.header()) << "service: " << m.service().c_str()
     << "\nstate: " << HealthStateName(m.state()) << "\ninputs:\n";
  for (const auto& in : m.inputs())
    os << "  - {topic: " << in.topic().c_str() << ", rate_hz: " << Num(in.rate_hz())
       << ", received: " << in.received() << ", deadline_misses: " << in.deadline_misses()
       << ", samples_lost: " << in.samples_lost() << ", rejected: " << in.rejected()
       << ", rejected_by_reason: "
       << List(in.rejected_by_reason(),
               [](const msg::RejectionCount& r) {
                 return std::string(r.reason().c_str()) + ": " + std::to_string(r.count());
               })
       << "}\n";
  os << "outputs_published: " << m.outputs_published()
     << "\ndeadline_misses: " << m.deadline_misses()
     << "\nlatency_ms: {p50: " << Num(m.latency_p50_ms()) << ", p99: " << Num(m.latency_p99_ms())
     << "}\nlast_error: \"" << m.last_error().c_str() << "\"\n";
  return os.str();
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
