// dds.naming: the wire names under native and ros2, and that a ros2-named
// pipeline is a different set of topics: its writers show up under rt/ names
// with rosidl's type names, ros2 readers get their samples, native readers
// do not. Domain 142.
#include "dds/topic_naming.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "dds/participant.hpp"
#include "dds/topic_directory.hpp"

namespace mapunc::dds {
namespace {

TEST(TopicNamingTest, Ros2NamesAreRtTopicsAndRosidlTypes) {
  EXPECT_EQ(WireTopicName("mapunc/map", TopicNaming::kNative), "mapunc/map");
  EXPECT_EQ(WireTopicName("mapunc/map", TopicNaming::kRos2), "rt/mapunc/map");
  EXPECT_EQ(WireTypeName("mapunc::msg::ProbVectorMap", TopicNaming::kNative),
            "mapunc::msg::ProbVectorMap");
  EXPECT_EQ(WireTypeName("mapunc::msg::ProbVectorMap", TopicNaming::kRos2),
            "mapunc::msg::dds_::ProbVectorMap_");
  for (const auto& t : AllTopics()) {
    EXPECT_EQ(WireTopicName(t.name, TopicNaming::kRos2).rfind("rt/mapunc/", 0), 0u) << t.name;
    const std::string type = WireTypeName(t.type_name, TopicNaming::kRos2);
    EXPECT_EQ(type.rfind("mapunc::msg::dds_::", 0), 0u) << type;
    EXPECT_EQ(type.back(), '_') << type;
  }
  EXPECT_THROW(WireTypeName("ProbVectorMap", TopicNaming::kRos2), std::invalid_argument);
  EXPECT_EQ(ParseTopicNaming("ros2", "x"), TopicNaming::kRos2);
  EXPECT_EQ(ParseTopicNaming("native", "x"), TopicNaming::kNative);
  try {
    ParseTopicNaming("ros", "--dds-naming");
    FAIL() << "accepted 'ros'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--dds-naming"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("native, ros2"), std::string::npos) << e.what();
  }
}

DdsOptions Options(TopicNaming naming) {
  DdsOptions o = LocalDdsOptions();
  o.domain_id = 142;
  o.profiles_file = std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml";
  o.naming = naming;
  return o;
}

TEST(TopicNamingTest, Ros2WritersAreSeenUnderRosNamesAndReachOnlyRos2Readers) {
  TopicDirectory directory;
  Participant native(Options(TopicNaming::kNative), "naming_native", &directory);
  Participant ros2_pub(Options(TopicNaming::kRos2), "naming_ros2_pub");
  Participant ros2_sub(Options(TopicNaming::kRos2), "naming_ros2_sub");
  EXPECT_EQ(ros2_pub.naming(), TopicNaming::kRos2);

  auto writer = ros2_pub.CreateWriter<msg::EgoState>(kEgoStateTopic);
  Inbox inbox;
  auto ros2_reader = ros2_sub.CreateReader<msg::EgoState>(kEgoStateTopic, &inbox);
  auto native_reader = native.CreateReader<msg::EgoState>(kEgoStateTopic, nullptr);
  // A native writer too: the native reader matches it, so it has done discovery.
  auto native_writer = native.CreateWriter<msg::EgoState>(kEgoStateTopic);
  ASSERT_TRUE(ros2_reader->WaitForMatch(1, std::chrono::seconds(30)));
  ASSERT_TRUE(native_reader->WaitForMatch(1, std::chrono::seconds(30)));

  // Discovery shows the ros2 writer as ROS 2 names it.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  bool seen = false;
  while (!seen && std::chrono::steady_clock::now() < end) {
    for (const auto& t : directory.Topics())
      if (t.name == "rt/mapunc/ego_state") {
        EXPECT_EQ(t.type_name, "mapunc::msg::dds_::EgoState_");
        seen = true;
      }
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(seen) << "no writer on rt/mapunc/ego_state discovered";

  msg::EgoState e;
  e.header().stamp_ns(1234);
  e.header().frame_id("global");
  e.yaw_rate_rps(0.25);
  bool got = false;
  for (int i = 0; i < 300 && !got; ++i) {  // until delivered (volatile: resend)
    ASSERT_TRUE(writer->Write(e));
    inbox.WaitFor(std::chrono::milliseconds(100));
    while (auto s = ros2_reader->Take()) {
      EXPECT_EQ(s->header().stamp_ns(), 1234);
      EXPECT_DOUBLE_EQ(s->yaw_rate_rps(), 0.25);
      got = true;
    }
  }
  EXPECT_TRUE(got);
  EXPECT_EQ(native_reader->Matched(), 1u) << "only its own native writer";
  EXPECT_EQ(native_reader->Stats().received, 0u);
  EXPECT_EQ(writer->Matched(), 1u) << "only the ros2 reader";
}

}  // namespace
}  // namespace mapunc::dds
