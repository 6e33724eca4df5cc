#include "dds/topic_probe.hpp"

#include <cmath>

#include "common/camera_model.hpp"
#include "common/time.hpp"
#include "dds/msg_text.hpp"

namespace mapunc::dds {
namespace {

template <class T>
struct Tag {
  using type = T;
};

// Calls f(Tag<T>{}) for the IDL type registered under `type_name`.
template <class F>
auto WithType(const std::string& type_name, F&& f) {
  if (type_name == "mapunc::msg::CameraRig") return f(Tag<msg::CameraRig>{});
  if (type_name == "mapunc::msg::CameraImage") return f(Tag<msg::CameraImage>{});
  if (type_name == "mapunc::msg::EgoState") return f(Tag<msg::EgoState>{});
  if (type_name == "mapunc::msg::TrackedObjects") return f(Tag<msg::TrackedObjects>{});
  if (type_name == "mapunc::msg::ProbVectorMap") return f(Tag<msg::ProbVectorMap>{});
  if (type_name == "mapunc::msg::PredictedTrajectories")
    return f(Tag<msg::PredictedTrajectories>{});
  if (type_name == "mapunc::msg::ServiceHealth") return f(Tag<msg::ServiceHealth>{});
  throw DdsError("no tool support for type " + type_name);
}

const TopicInfo& Registered(const std::string& topic) {
  for (const auto& t : AllTopics())
    if (t.name == topic) return t;
  throw DdsError("topic '" + topic + "' is not in the topic registry (see `mapunc topic list`)");
}

// Enough queue for a tool thread that wakes every 50 ms, but no more than a
// few camera frames (4.3 MB each).
size_t QueueFor(const std::string& topic) {
  return Registered(topic).qos_profile == "camera_image" ? 4 : 64;
}

template <class T>
class TypedProbe : public TopicProbe {
 public:
  TypedProbe(Participant& p, const std::string& topic, Inbox* inbox, bool with_text)
      : reader_(p.CreateReader<T>(topic, inbox, QueueFor(topic))), with_text_(with_text) {}
  std::optional<ProbeSample> Take() override {
    auto r = reader_->TakeReceived();
    if (!r) return std::nullopt;
    ProbeSample s;
    s.receive_mono_ns = r->receive_mono_ns;
    s.source_timestamp_ns = r->source_timestamp_ns;
    s.stamp_ns = r->sample.header().stamp_ns();
    s.seq = r->sample.header().seq();
    s.producer = r->sample.header().producer().c_str();
    if (with_text_) {
      typename PubSubTypeOf<T>::type type;
      s.cdr_bytes = type.getSerializedSizeProvider(&r->sample)();
      s.text = ToText(r->sample);
    }
    return s;
  }
  EndpointStats Stats() const override { return reader_->Stats(); }
  size_t Matched() const override { return reader_->Matched(); }

 private:
  std::unique_ptr<Reader<T>> reader_;
  bool with_text_;
};

// --- Synthetic samples ---------------------------------------------------------

void Stamp(msg::MessageHeader& h, const char* frame) {
  h.stamp_ns(WallNowNs());
  h.frame_id(frame);
}

void SetYaw(msg::Pose& p, double yaw) {
  p.orientation().w(std::cos(yaw / 2));
  p.orientation().x(0.0);
  p.orientation().y(0.0);
  p.orientation().z(std::sin(yaw / 2));
}

}  // namespace

void FillSynthetic(msg::CameraRig& m, uint32_t, const std::string&) {
  Stamp(m.header(), "ego");
  m.cameras().clear();
  for (int i = 0; i < kNumCameras; ++i) {
    msg::CameraCalibration c;
    c.camera_id(kCameraChannels[i]);
    c.width_px(1600);
    c.height_px(900);
    c.fx_px(1266.4);
    c.fy_px(1266.4);
    c.cx_px(816.3);
    c.cy_px(491.5);
    c.sensor_to_ego().position_m().x(1.0);
    c.sensor_to_ego().position_m().z(1.5);
    // Looking roughly where the nuScenes rig looks (kCameraChannels order):
    // camera frame x right, y down, z forward.
    constexpr double kYawDeg[6] = {0.0, -55.0, 55.0, 180.0, 110.0, -110.0};
    const double yaw = kYawDeg[i] * kPi / 180.0;
    const Eigen::Quaterniond q = QuatFromYaw(yaw) * Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5);
    c.sensor_to_ego().orientation().w(q.w());
    c.sensor_to_ego().orientation().x(q.x());
    c.sensor_to_ego().orientation().y(q.y());
    c.sensor_to_ego().orientation().z(q.z());
    m.cameras().push_back(c);
  }
}

void FillSynthetic(msg::CameraImage& m, uint32_t i, const std::string& topic) {
  Stamp(m.header(), "");
  // "mapunc/camera/<CH>/image" -> <CH>
  const size_t a = topic.find("/camera/"), b = topic.rfind("/image");
  const std::string ch = (a != std::string::npos && b != std::string::npos && b > a + 8)
                             ? topic.substr(a + 8, b - a - 8)
                             : "CAM_FRONT";
  m.header().frame_id("camera:" + ch.substr(0, 24));
  m.camera_id(ch);
  m.encoding("bgr8");
  m.width_px(1600);
  m.height_px(900);
  const size_t size = 1600u * 900u * 3u;
  if (m.data().size() != size) {  // full frame once; later frames change one row
    m.data().resize(size);
    for (size_t k = 0; k < size; ++k) m.data()[k] = static_cast<uint8_t>((k / 3) % 251);
  }
  const size_t row = (i % 900) * 1600u * 3u;
  for (size_t k = 0; k < 1600u * 3u; ++k) m.data()[row + k] = static_cast<uint8_t>(i);
}

void FillSynthetic(msg::EgoState& m, uint32_t i, const std::string&) {
  Stamp(m.header(), "global");
  m.pose_global().position_m().x(1.0 * i);
  m.pose_global().position_m().y(0.0);
  SetYaw(m.pose_global(), 0.0);
  m.velocity_mps().x(10.0);
  m.yaw_rate_rps(0.0);
}

void FillSynthetic(msg::TrackedObjects& m, uint32_t i, const std::string&) {
  Stamp(m.header(), "global");
  m.objects().clear();
  for (uint32_t k = 0; k < 5; ++k) {
    msg::TrackedObject o;
    o.track_id(k + 1);
    o.object_class(k == 4 ? msg::OBJECT_PEDESTRIAN : msg::OBJECT_VEHICLE);
    o.position_m().x(10.0 * k + 0.5 * i);
    o.position_m().y(3.5 * (k % 2));
    o.velocity_mps().x(5.0);
    o.size_m().x(4.5);
    o.size_m().y(1.9);
    o.size_m().z(1.6);
    o.existence_probability(0.9f);
    m.objects().push_back(o);
  }
}

void FillSynthetic(msg::ProbVectorMap& m, uint32_t i, const std::string&) {
  Stamp(m.header(), "ego");
  m.ego_pose().position_m().x(1.0 * i);
  SetYaw(m.ego_pose(), 0.0);
  m.range_x_m(60.0f);
  m.range_y_m(30.0f);
  m.class_names({"divider", "ped_crossing", "boundary", "centerline"});
  m.elements().clear();
  for (uint32_t e = 0; e < 8; ++e) {
    msg::MapElement el;
    el.element_id(e);
    el.class_probabilities({0.7f, 0.1f, 0.1f, 0.1f});
    el.score(0.8f);
    el.closed(false);
    for (int v = 0; v < 20; ++v) {
      msg::MapVertex x;
      x.x_m(-30.0f + 3.0f * v);
      x.y_m(-14.0f + 4.0f * e);
      x.b_x_m(0.2f + 0.01f * v);
      x.b_y_m(0.1f);
      el.vertices().push_back(x);
    }
    m.elements().push_back(el);
  }
  m.valid(true);
}

void FillSynthetic(msg::PredictedTrajectories& m, uint32_t i, const std::string&) {
  Stamp(m.header(), "global");
  m.header().input_stamps_ns({m.header().stamp_ns() - 50'000'000, m.header().stamp_ns()});
  m.step_ns(100'000'000);
  m.map_used(true);
  m.map_uncertainty_used(true);
  m.agents().clear();
  for (uint32_t a = 0; a < 5; ++a) {
    msg::AgentPrediction ap;
    ap.track_id(a + 1);
    ap.object_class(msg::OBJECT_VEHICLE);
    for (int k = 0; k < 6; ++k) {
      msg::TrajectoryMode mode;
      mode.probability(1.0f / 6.0f);
      for (int s = 0; s < 30; ++s) {
        msg::TrajectoryPoint p;
        p.x_m(10.0f * a + 0.5f * (s + 1) + 0.05f * i);
        p.y_m(0.1f * (k - 2.5f) * (s + 1));
        p.b_x_m(0.05f * (s + 1));
        p.b_y_m(0.03f * (s + 1));
        mode.points().push_back(p);
      }
      ap.modes().push_back(mode);
    }
    m.agents().push_back(ap);
  }
}

void FillSynthetic(msg::ServiceHealth& m, uint32_t i, const std::string&) {
  Stamp(m.header(), "");
  m.service("pub_test");
  m.state(msg::HEALTH_OK);
  m.outputs_published(i);
}

namespace {

template <class T>
class TypedPublisher : public SyntheticPublisher {
 public:
  TypedPublisher(Participant& p, const std::string& topic)
      : topic_(topic), writer_(p.CreateWriter<T>(topic)) {}
  bool Publish(uint32_t index) override {
    FillSynthetic(sample_, index, topic_);
    return writer_->Write(sample_);
  }
  EndpointStats Stats() const override { return writer_->Stats(); }
  size_t Matched() const override { return writer_->Matched(); }

 private:
  std::string topic_;
  std::unique_ptr<Writer<T>> writer_;
  T sample_;  // reused: a camera frame is built once, then only one row changes
};

}  // namespace

std::unique_ptr<TopicProbe> TopicProbe::Create(Participant& participant, const std::string& topic,
                                               Inbox* inbox, bool with_text) {
  return WithType(Registered(topic).type_name, [&](auto tag) -> std::unique_ptr<TopicProbe> {
    using T = typename decltype(tag)::type;
    return std::make_unique<TypedProbe<T>>(participant, topic, inbox, with_text);
  });
}

std::unique_ptr<SyntheticPublisher> SyntheticPublisher::Create(Participant& participant,
                                                               const std::string& topic) {
  return WithType(Registered(topic).type_name,
                  [&](auto tag) -> std::unique_ptr<SyntheticPublisher> {
                    using T = typename decltype(tag)::type;
                    return std::make_unique<TypedPublisher<T>>(participant, topic);
                  });
}

}  // namespace mapunc::dds
