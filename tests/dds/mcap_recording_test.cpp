// MCAP recordings of mapunc topics decoded by Foxglove's own libraries (npm:
// @mcap/core, @foxglove/omgidl-parser, @foxglove/omgidl-serialization; run
// by node, tests/recording/node/decode_mcap.js), never by mapunc code: one
// sample of every topic type, filled field by field (full_samples.hpp, long
// sequences shortened), decodes to the values written — so the IDL text
// embedded as the schema, the CDR bytes and the MCAP framing all hold up.
// The channel metadata carries each topic's writer QoS. Domain id 182.
#include "dds/mcap_recording.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "dds/cdr_codec.hpp"
#include "dds/idl_schemas.hpp"
#include "dds/offered_qos.hpp"
#include "dds/participant.hpp"
#include "dds/topic_registry.hpp"
#include "full_samples.hpp"
#include "tests/support/localhost_dds.hpp"
#include "tests/support/node_script.hpp"

namespace mapunc::dds {
namespace {

using nlohmann::json;
using namespace mapunc::dds::testing;

constexpr int kDomain = 182;

DdsOptions TestDds() { return mapunc::testing::LocalhostDds(kDomain); }

// MaxString runs past '~' into bytes that are not UTF-8 text, which a
// JavaScript decoder turns into U+FFFD: text fields here stay printable ASCII.
std::string Printable(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) > '~') c = static_cast<char>('a' + c % 26);
  return s;
}

// The full samples with their long sequences cut, so the decoded JSON stays
// small, and their text printable.
struct Samples {
  msg::CameraImage image = FullImage();
  msg::CameraRig rig = FullRig();
  msg::EgoState ego = FullEgo();
  msg::TrackedObjects tracks = FullTracks();
  msg::ProbVectorMap map = FullMap();
  msg::PredictedTrajectories predictions = FullPredictions();
  msg::ServiceHealth health = FullHealth();
  Samples() {
    image.data().resize(1000);
    tracks.objects().resize(5);
    map.elements().resize(3);
    predictions.agents().resize(2);
    for (auto& c : rig.cameras()) c.camera_id(Printable(c.camera_id().to_string()));
    for (auto& n : map.class_names()) n = Printable(n.to_string());
    health.service(Printable(health.service().to_string()));
    for (auto& i : health.inputs()) i.topic(Printable(i.topic().to_string()));
  }
};

const json& Topic(const json& decoded, const std::string& name) {
  for (const auto& t : decoded["topics"])
    if (t["topic"] == name) return t;
  static const json none;
  ADD_FAILURE() << "topic " << name << " not in the decoded file";
  return none;
}

const json& Only(const json& decoded, const std::string& topic) {
  const json& t = Topic(decoded, topic);
  static const json none = json::object();
  if (!t.is_object() || t["messages"].size() != 1) {
    ADD_FAILURE() << topic << ": expected one message";
    return none;
  }
  return t["messages"][0];
}

void ExpectHeader(const json& h, msg::MessageHeader& want) {
  EXPECT_EQ(h["stamp_ns"], std::to_string(want.stamp_ns()));
  EXPECT_EQ(h["publish_time_ns"], std::to_string(want.publish_time_ns()));
  EXPECT_EQ(h["seq"], want.seq());
  EXPECT_EQ(h["frame_id"], want.frame_id().to_string());
  EXPECT_EQ(h["producer"], want.producer().to_string());
  ASSERT_EQ(h["input_stamps_ns"].size(), want.input_stamps_ns().size());
  for (size_t i = 0; i < want.input_stamps_ns().size(); ++i)
    EXPECT_EQ(h["input_stamps_ns"][i], std::to_string(want.input_stamps_ns()[i]));
}

TEST(IdlSchemaTest, EveryTopicTypeHasSelfContainedIdlText) {
  for (const TopicInfo& t : AllTopics()) {
    const std::string& idl = IdlSchemaText(t.type_name);
    const std::string name = t.type_name.substr(t.type_name.rfind("::") + 2);
    EXPECT_NE(idl.find("struct " + name + " {"), std::string::npos) << t.type_name;
    EXPECT_NE(idl.find("struct MessageHeader {"), std::string::npos)
        << t.type_name << ": the included mapunc_common.idl is not inlined";
    EXPECT_EQ(idl.find("\n#"), std::string::npos) << t.type_name << ": a preprocessor line";
    EXPECT_NE(idl[0], '#') << t.type_name;
  }
  EXPECT_THROW(IdlSchemaText("mapunc::msg::NoSuchType"), std::out_of_range);
}

TEST(OfferedQosTest, DescribesTheRoleWriterProfile) {
  Participant p(TestDds(), "qos_test");
  const OfferedQos map = DescribeOfferedQos(p, FindTopic(kMapTopic));
  EXPECT_EQ(map.role, "map");
  // configs/dds/localhost.xml: map_writer is reliable, transient local, keep last 1.
  EXPECT_NE(map.yaml.find("  reliability: 1\n"), std::string::npos) << map.yaml;
  EXPECT_NE(map.yaml.find("  durability: 1\n"), std::string::npos) << map.yaml;
  EXPECT_NE(map.yaml.find("- history: 1\n  depth: 1\n"), std::string::npos) << map.yaml;
  EXPECT_NE(map.summary.find("reliable transient_local keep_last(1) deadline 0.25 s"),
            std::string::npos)
      << map.summary;
  const OfferedQos image = DescribeOfferedQos(p, FindTopic(CameraImageTopic("CAM_FRONT")));
  EXPECT_EQ(image.role, "camera_image");
  EXPECT_NE(image.yaml, map.yaml);
}

TEST(McapRecordingTest, EveryTopicTypeDecodesWithFoxglovesLibrariesToTheValuesWritten) {
  const std::string path =
      ::testing::TempDir() + "/mcap_types_" + std::to_string(::getpid()) + ".mcap";
  Samples s;
  {
    Participant p(TestDds(), "mcap_test");
    McapRecording rec(path);
    auto add = [&](const std::string& topic, const std::vector<uint8_t>& cdr, int64_t t) {
      const TopicInfo& info = FindTopic(topic);
      rec.AddTopic(info, DescribeOfferedQos(p, info));
      ASSERT_FALSE(cdr.empty()) << topic;
      ASSERT_TRUE(rec.Write(topic, t, t - 5, cdr)) << topic;
    };
    add(CameraImageTopic("CAM_FRONT"), SerializeCdr(s.image), 1000);
    add(kCameraRigTopic, SerializeCdr(s.rig), 2000);
    add(kEgoStateTopic, SerializeCdr(s.ego), 3000);
    add(kTracksTopic, SerializeCdr(s.tracks), 4000);
    add(kMapTopic, SerializeCdr(s.map), 5000);
    add(kPredictionsTopic, SerializeCdr(s.predictions), 6000);
    add(kHealthTopic, SerializeCdr(s.health), 7000);
    EXPECT_FALSE(rec.Write("mapunc/not_added", 1, 1, {0, 1, 0, 0}));
    ASSERT_TRUE(rec.Close());
  }
  const auto r = mapunc::testing::RunNode(mapunc::testing::NodeScript("decode_mcap.js"),
                                          {path, "--dump", "--no-checks"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = json::parse(r.out);
  ASSERT_EQ(d["topics"].size(), 7u) << r.out.substr(0, 2000);

  for (const auto& t : d["topics"]) {
    const TopicInfo& info = FindTopic(t["topic"]);
    EXPECT_EQ(t["type"], info.type_name);
    EXPECT_EQ(t["metadata"][kMcapQosRoleKey], info.qos_profile);
    EXPECT_NE(t["metadata"][kMcapOfferedQosKey].get<std::string>().find("reliability:"),
              std::string::npos);
  }

  const json& im = Only(d, CameraImageTopic("CAM_FRONT"));
  ExpectHeader(im["header"], s.image.header());
  EXPECT_EQ(im["camera_id"], s.image.camera_id().to_string());
  EXPECT_EQ(im["encoding"], s.image.encoding().to_string());
  EXPECT_EQ(im["width_px"], s.image.width_px());
  EXPECT_EQ(im["data"]["length"], 1000);
  int64_t sum = 0;
  for (uint8_t b : s.image.data()) sum += b;
  EXPECT_EQ(im["data"]["sum"], sum);

  const json& rig = Only(d, kCameraRigTopic);
  ExpectHeader(rig["header"], s.rig.header());
  ASSERT_EQ(rig["cameras"].size(), 12u);
  for (size_t i = 0; i < 12; ++i) {
    auto& c = s.rig.cameras()[i];
    EXPECT_EQ(rig["cameras"][i]["camera_id"], c.camera_id().to_string());
    EXPECT_EQ(rig["cameras"][i]["height_px"], c.height_px());
    EXPECT_EQ(rig["cameras"][i]["cy_px"].get<double>(), c.cy_px());
    EXPECT_EQ(rig["cameras"][i]["sensor_to_ego"]["orientation"]["x"].get<double>(),
              c.sensor_to_ego().orientation().x());
  }

  const json& ego = Only(d, kEgoStateTopic);
  ExpectHeader(ego["header"], s.ego.header());
  EXPECT_EQ(ego["pose_global"]["position_m"]["y"].get<double>(),
            s.ego.pose_global().position_m().y());
  EXPECT_EQ(ego["yaw_rate_rps"].get<double>(), s.ego.yaw_rate_rps());
  EXPECT_EQ(ego["acceleration_mps2"]["z"].get<double>(), s.ego.acceleration_mps2().z());

  const json& tracks = Only(d, kTracksTopic);
  ExpectHeader(tracks["header"], s.tracks.header());
  ASSERT_EQ(tracks["objects"].size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    auto& o = s.tracks.objects()[i];
    EXPECT_EQ(tracks["objects"][i]["track_id"], o.track_id());
    EXPECT_EQ(tracks["objects"][i]["object_class"], static_cast<int>(o.object_class()));
    EXPECT_EQ(tracks["objects"][i]["size_m"]["x"].get<double>(), o.size_m().x());
    EXPECT_EQ(tracks["objects"][i]["existence_probability"].get<double>(),
              static_cast<double>(o.existence_probability()));
  }

  const json& map = Only(d, kMapTopic);
  ExpectHeader(map["header"], s.map.header());
  EXPECT_EQ(map["range_x_m"].get<double>(), static_cast<double>(s.map.range_x_m()));
  EXPECT_EQ(map["valid"], true);
  ASSERT_EQ(map["class_names"].size(), 8u);
  EXPECT_EQ(map["class_names"][7], s.map.class_names()[7].to_string());
  ASSERT_EQ(map["elements"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    auto& e = s.map.elements()[i];
    const json& je = map["elements"][i];
    EXPECT_EQ(je["element_id"], e.element_id());
    EXPECT_EQ(je["closed"], e.closed());
    ASSERT_EQ(je["class_probabilities"].size(), 8u);
    EXPECT_EQ(je["class_probabilities"][5].get<double>(),
              static_cast<double>(e.class_probabilities()[5]));
    ASSERT_EQ(je["vertices"].size(), 100u);
    for (size_t v = 0; v < 100; v += 33) {
      EXPECT_EQ(je["vertices"][v]["x_m"].get<double>(), static_cast<double>(e.vertices()[v].x_m()));
      EXPECT_EQ(je["vertices"][v]["b_y_m"].get<double>(),
                static_cast<double>(e.vertices()[v].b_y_m()));
    }
  }

  const json& pred = Only(d, kPredictionsTopic);
  ExpectHeader(pred["header"], s.predictions.header());
  EXPECT_EQ(pred["step_ns"], "100000000");
  EXPECT_EQ(pred["map_used"], true);
  ASSERT_EQ(pred["agents"].size(), 2u);
  for (size_t a = 0; a < 2; ++a) {
    auto& ag = s.predictions.agents()[a];
    const json& ja = pred["agents"][a];
    EXPECT_EQ(ja["track_id"], ag.track_id());
    EXPECT_EQ(ja["object_class"], static_cast<int>(ag.object_class()));
    ASSERT_EQ(ja["modes"].size(), 10u);
    EXPECT_EQ(ja["modes"][9]["probability"].get<double>(),
              static_cast<double>(ag.modes()[9].probability()));
    ASSERT_EQ(ja["modes"][0]["points"].size(), 80u);
    EXPECT_EQ(ja["modes"][0]["points"][79]["y_m"].get<double>(),
              static_cast<double>(ag.modes()[0].points()[79].y_m()));
  }

  const json& h = Only(d, kHealthTopic);
  ExpectHeader(h["header"], s.health.header());
  EXPECT_EQ(h["service"], s.health.service().to_string());
  EXPECT_EQ(h["state"], static_cast<int>(msg::HealthState::HEALTH_DEGRADED));
  ASSERT_EQ(h["inputs"].size(), 16u);
  EXPECT_EQ(h["inputs"][15]["topic"], s.health.inputs()[15].topic().to_string());
  EXPECT_EQ(h["inputs"][15]["rejected"], std::to_string(s.health.inputs()[15].rejected()));
  EXPECT_EQ(h["latency_p99_ms"].get<double>(), static_cast<double>(s.health.latency_p99_ms()));
  EXPECT_EQ(h["last_error"], s.health.last_error().to_string());
  std::remove(path.c_str());
}

TEST(McapRecordingTest, TheDecoderFailsOnBytesThatAreNotTheSchemasType) {
  // The check has teeth: a map payload on the tracks channel must not decode.
  const std::string path =
      ::testing::TempDir() + "/mcap_wrong_" + std::to_string(::getpid()) + ".mcap";
  {
    Participant p(TestDds(), "mcap_wrong_test");
    McapRecording rec(path);
    const TopicInfo& info = FindTopic(kHealthTopic);
    rec.AddTopic(info, DescribeOfferedQos(p, info));
    std::vector<uint8_t> junk = {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0x7f, 1, 2, 3};
    ASSERT_TRUE(rec.Write(kHealthTopic, 10, 10, junk));
  }
  const auto r =
      mapunc::testing::RunNode(mapunc::testing::NodeScript("decode_mcap.js"), {path, "--dump"});
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find("does not decode"), std::string::npos) << r.err;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace mapunc::dds
