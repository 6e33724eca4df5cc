// What `mapunc topic echo` prints is YAML a program can read: every message type, with long
// sequences elided as {size, first, last}.
#include "dds/msg_text.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "dds/topic_probe.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::dds {
namespace {

template <class M>
YAML::Node Parsed(const std::string& topic) {
  M m;
  FillSynthetic(m, 3, topic);
  const std::string text = ToText(m);
  YAML::Node n;
  EXPECT_NO_THROW(n = YAML::Load(text)) << text;
  EXPECT_TRUE(n.IsMap()) << text;
  EXPECT_TRUE(n["header"]["stamp_ns"].IsScalar()) << text;
  return n;
}

TEST(MsgText, EveryTypeIsValidYamlWithItsFields) {
  EXPECT_EQ(Parsed<msg::CameraImage>(CameraImageTopic("CAM_BACK"))["camera_id"].as<std::string>(),
            "CAM_BACK");
  EXPECT_GT(Parsed<msg::CameraRig>(kCameraRigTopic)["cameras"].size(), 0u);
  EXPECT_EQ(Parsed<msg::EgoState>(kEgoStateTopic)["velocity_mps"].size(), 3u);
  EXPECT_TRUE(Parsed<msg::TrackedObjects>(kTracksTopic)["objects"].IsSequence());
  EXPECT_TRUE(Parsed<msg::ServiceHealth>(kHealthTopic)["inputs"].IsSequence());
  const YAML::Node map = Parsed<msg::ProbVectorMap>(kMapTopic);
  ASSERT_GT(map["elements"].size(), 0u);
  EXPECT_NO_THROW(map["elements"][0]["score"].as<double>());
  const YAML::Node pred = Parsed<msg::PredictedTrajectories>(kPredictionsTopic);
  ASSERT_GT(pred["agents"].size(), 0u);
  // 30 points per mode: elided, with the size said.
  const YAML::Node points = pred["agents"][0]["modes"][0]["points"];
  ASSERT_TRUE(points.IsMap()) << points;
  EXPECT_EQ(points["size"].as<int>(), 30);
  EXPECT_EQ(points["first"].size(), 3u);
  EXPECT_NO_THROW(points["last"]["b_x_m"].as<double>());
}

TEST(MsgText, StringsThatLookLikeYamlStayStrings) {
  msg::ServiceHealth m;
  FillSynthetic(m, 0, kHealthTopic);
  m.last_error("camera: 'CAM_BACK' # refused: [bad]");
  EXPECT_EQ(YAML::Load(ToText(m))["last_error"].as<std::string>(),
            "camera: 'CAM_BACK' # refused: [bad]");
}

}  // namespace
}  // namespace mapunc::dds
