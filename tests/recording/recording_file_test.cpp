// Either recording format through one view (recording/recording_file.hpp):
// the same messages written as a bag and as MCAP give the same topics,
// counts, times and bytes; the format is told by content, not by name.
#include "recording/recording_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "recording/mcap_writer.hpp"

namespace mapunc {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/mapunc_recfile_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<BagMessage> Messages() {
  std::vector<BagMessage> out;
  for (int i = 0; i < 40; ++i) {
    BagMessage m;
    m.topic = i % 3 == 0 ? "mapunc/tracks" : "mapunc/map";
    m.receive_time_ns = 5'000'000'000LL + i * 50'000'000LL;
    m.source_stamp_ns = 9'000 + i;
    m.data.assign(10 + i, static_cast<uint8_t>(i));
    out.push_back(m);
  }
  return out;
}

// Same messages in both formats; the bag named .mcap and the MCAP file .db3,
// so only the content can tell them apart.
void WriteBoth(const std::string& bag_path, const std::string& mcap_path) {
  BagWriter bag(bag_path);
  bag.AddTopic("mapunc/map", "mapunc::msg::ProbVectorMap");
  bag.AddTopic("mapunc/tracks", "mapunc::msg::TrackedObjects");
  McapWriter mcap(mcap_path, "test");
  const uint16_t map =
      mcap.AddChannel("mapunc/map", mcap.AddSchema("mapunc::msg::ProbVectorMap", "omgidl", "x"),
                      "cdr", {{"qos_profile", "map"}});
  const uint16_t tracks = mcap.AddChannel(
      "mapunc/tracks", mcap.AddSchema("mapunc::msg::TrackedObjects", "omgidl", "y"), "cdr", {});
  for (const BagMessage& m : Messages()) {
    ASSERT_TRUE(bag.Write(m));
    ASSERT_TRUE(mcap.Write(m.topic == "mapunc/map" ? map : tracks, m.receive_time_ns,
                           m.receive_time_ns, m.data.data(), m.data.size()));
  }
}

TEST(RecordingFileTest, BagAndMcapOfTheSameMessagesLookAlike) {
  const std::string bag_path = TempPath("bag.mcap"), mcap_path = TempPath("mcap.db3");
  WriteBoth(bag_path, mcap_path);
  EXPECT_EQ(DetectRecordingFormat(bag_path), RecordingFormat::kSqliteBag);
  EXPECT_EQ(DetectRecordingFormat(mcap_path), RecordingFormat::kMcap);

  const RecordingInfo a = InspectRecording(bag_path), b = InspectRecording(mcap_path);
  for (const RecordingInfo* info : {&a, &b}) {
    EXPECT_TRUE(info->complete);
    EXPECT_EQ(info->messages, 40);
    EXPECT_EQ(info->start_ns, 5'000'000'000LL);
    EXPECT_EQ(info->end_ns, 5'000'000'000LL + 39 * 50'000'000LL);
    EXPECT_DOUBLE_EQ(info->DurationS(), 1.95);
    ASSERT_EQ(info->topics.size(), 2u);
    EXPECT_EQ(info->topics[0].name, "mapunc/map");
    EXPECT_EQ(info->topics[0].type, "mapunc::msg::ProbVectorMap");
    EXPECT_EQ(info->topics[0].messages, 26);
    EXPECT_EQ(info->topics[1].name, "mapunc/tracks");
    EXPECT_EQ(info->topics[1].messages, 14);
    EXPECT_EQ(info->topics[1].first_ns, 5'000'000'000LL);
    EXPECT_EQ(info->topics[1].last_ns, 5'000'000'000LL + 39 * 50'000'000LL);
  }
  EXPECT_EQ(b.topics[0].schema_encoding, "omgidl");
  EXPECT_EQ(b.topics[0].metadata.at("qos_profile"), "map");

  for (const std::string& path : {bag_path, mcap_path}) {
    std::vector<BagMessage> got;
    ForEachRecordedMessage(path, {"mapunc/tracks"}, [&](const BagMessage& m) { got.push_back(m); });
    std::vector<BagMessage> want;
    for (const BagMessage& m : Messages())
      if (m.topic == "mapunc/tracks") want.push_back(m);
    ASSERT_EQ(got.size(), want.size()) << path;
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].topic, want[i].topic);
      EXPECT_EQ(got[i].receive_time_ns, want[i].receive_time_ns);
      EXPECT_EQ(got[i].data, want[i].data);
    }
  }
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((bag_path + suffix).c_str());
  std::remove(mcap_path.c_str());
}

TEST(RecordingFileTest, AFileOfNeitherFormatIsRefusedNamingIt) {
  const std::string path = TempPath("junk.db3");
  {
    std::ofstream f(path);
    f << "0123456789abcdefghij\n";
  }
  try {
    InspectRecording(path);
    FAIL() << "junk accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(InspectRecording(path + ".missing"), std::runtime_error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace mapunc
