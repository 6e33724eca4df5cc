// `mapunc record` as a separate process, against writers in this process:
// every sample arrives in the bag byte-identical, with its header stamp, and
// in the MCAP file beside it; SIGINT stops the recorder cleanly with both
// files flushed and complete.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include "dds/bag_io.hpp"
#include "dds/mcap_recording.hpp"
#include "dds/participant.hpp"
#include "dds/topic_registry.hpp"
#include "recording/mcap_reader.hpp"
#include "run/child_process.hpp"
#include "tests/support/localhost_dds.hpp"

namespace mapunc::dds {
namespace {

constexpr int kDomain = 52;

DdsOptions TestDds() { return mapunc::testing::LocalhostDds(kDomain); }

TEST(RecordCommandTest, RecordsEverySampleByteIdenticalAndStopsOnSigint) {
  const std::string bag_path =
      ::testing::TempDir() + "/record_cmd_" + std::to_string(::getpid()) + ".db3";
  const std::string log = bag_path + ".log";
  run::ChildProcess recorder("record",
                             {std::string(MAPUNC_BIN_DIR) + "/mapunc", "record", "--topics",
                              "mapunc/tracks,mapunc/ego_state", "--out", bag_path, "--domain-id",
                              std::to_string(kDomain), "--dds-profiles", TestDds().profiles_file},
                             log);

  Participant participant(TestDds(), "record_test");
  auto tracks_writer = participant.CreateWriter<msg::TrackedObjects>(kTracksTopic);
  auto ego_writer = participant.CreateWriter<msg::EgoState>(kEgoStateTopic);
  ASSERT_TRUE(tracks_writer->WaitForMatch(1, std::chrono::seconds(30)));
  ASSERT_TRUE(ego_writer->WaitForMatch(1, std::chrono::seconds(30)));
  // A writer can match a reader before that reader has matched the writer, and
  // samples sent in between are dropped; so probes (stamp 1, not counted) go
  // out until the recorder has stored one of each.
  for (int tries = 0; tries < 300; ++tries) {
    msg::TrackedObjects probe_tracks;
    probe_tracks.header().stamp_ns(1);
    msg::EgoState probe_ego;
    probe_ego.header().stamp_ns(1);
    ASSERT_TRUE(tracks_writer->Write(probe_tracks));
    ASSERT_TRUE(ego_writer->Write(probe_ego));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    try {
      BagReader peek(bag_path);
      if (peek.Count(kTracksTopic) > 0 && peek.Count(kEgoStateTopic) > 0) break;
    } catch (const std::exception&) {
    }
  }

  std::vector<msg::TrackedObjects> sent_tracks;
  std::vector<msg::EgoState> sent_ego;
  for (int i = 0; i < 30; ++i) {
    msg::TrackedObjects t;
    t.header().stamp_ns(5'000'000'000LL + i * 100'000'000LL);
    t.header().frame_id("global");
    for (int k = 0; k < i % 5; ++k) {
      msg::TrackedObject o;
      o.track_id(static_cast<uint32_t>(k));
      o.position_m().x(i + 0.5 * k);
      o.yaw_rad(0.1 * k);
      t.objects().push_back(o);
    }
    ASSERT_TRUE(tracks_writer->Write(t));  // fills publish time and seq, as a service would
    sent_tracks.push_back(t);
    msg::EgoState e;
    e.header().stamp_ns(t.header().stamp_ns());
    e.pose_global().position_m().x(2.0 * i);
    ASSERT_TRUE(ego_writer->Write(e));
    sent_ego.push_back(e);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Reliable topics: wait (generously) until the recorder has stored them all.
  int64_t probes = 0;
  {
    BagReader peek(bag_path);
    probes = peek.Count("");
  }
  for (int tries = 0; tries < 100; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    try {
      BagReader peek(bag_path);
      if (peek.Count("") >= probes + 60) break;
    } catch (const std::exception&) {
    }
  }
  recorder.Signal(SIGINT);
  const auto status = recorder.WaitFor(std::chrono::seconds(30));
  ASSERT_TRUE(status.has_value()) << "recorder did not stop on SIGINT";
  EXPECT_TRUE(status->Success()) << status->Describe();

  BagReader bag(bag_path);
  // The real samples (after the probes) in one window of source stamps.
  auto real = [](const BagMessage& m) { return m.source_stamp_ns >= 5'000'000'000LL; };
  int64_t n_tracks = 0, n_ego = 0;
  bag.ForEach(kTracksTopic, [&](const BagMessage& m) { n_tracks += real(m); });
  bag.ForEach(kEgoStateTopic, [&](const BagMessage& m) { n_ego += real(m); });
  EXPECT_EQ(n_tracks, 30);
  EXPECT_EQ(n_ego, 30);
  size_t i = 0;
  int64_t previous_receive = 0;
  bag.ForEach(kTracksTopic, [&](const BagMessage& m) {
    if (!real(m)) return;
    ASSERT_LT(i, sent_tracks.size());
    EXPECT_EQ(m.data, SerializeSample(sent_tracks[i])) << "tracks " << i;
    EXPECT_EQ(m.source_stamp_ns, sent_tracks[i].header().stamp_ns());
    EXPECT_GE(m.receive_time_ns, previous_receive);
    // Received after it was published (same machine, same wall clock).
    EXPECT_GE(m.receive_time_ns, sent_tracks[i].header().publish_time_ns());
    previous_receive = m.receive_time_ns;
    ++i;
  });
  EXPECT_EQ(i, sent_tracks.size());
  std::vector<msg::EgoState> ego;
  for (const auto& e : ReadSamples<msg::EgoState>(bag, kEgoStateTopic))
    if (const_cast<msg::EgoState&>(e).header().stamp_ns() >= 5'000'000'000LL) ego.push_back(e);
  ASSERT_EQ(ego.size(), sent_ego.size());
  for (size_t k = 0; k < ego.size(); ++k) EXPECT_TRUE(ego[k] == sent_ego[k]) << "ego " << k;

  // The MCAP copy beside it holds the same messages, byte for byte, complete.
  const std::string mcap_path = McapPathBeside(bag_path);
  McapReader mcap(mcap_path);
  std::map<std::string, std::vector<std::vector<uint8_t>>> in_mcap, in_bag;
  mcap.ForEach([&](const McapChannel& c, const McapMessage& m) {
    in_mcap[c.topic].emplace_back(m.data, m.data + m.size);
  });
  bag.ForEach("", [&](const BagMessage& m) { in_bag[m.topic].push_back(m.data); });
  EXPECT_TRUE(mcap.complete());
  EXPECT_EQ(in_mcap, in_bag);
  EXPECT_EQ(in_mcap[kTracksTopic].size(), static_cast<size_t>(bag.Count(kTracksTopic)));
  for (const auto& [id, c] : mcap.channels())
    EXPECT_EQ(c.metadata.at(kMcapQosRoleKey), FindTopic(c.topic).qos_profile) << c.topic;
  std::remove(mcap_path.c_str());
  for (const char* suffix : {"", "-wal", "-shm", ".log"}) std::remove((bag_path + suffix).c_str());
}

// `mapunc record` killed with SIGKILL: the .db3 alone, copied without its
// -wal, opens and holds every message committed before the kill (the recorder
// commits at least every 2 s and checkpoints each commit into the .db3).
TEST(RecordCommandTest, SigkilledRecordersDb3AloneHoldsEveryCommittedMessage) {
  constexpr int kKillDomain = 130;
  DdsOptions dds = TestDds();
  dds.domain_id = kKillDomain;
  const std::string bag_path =
      ::testing::TempDir() + "/record_kill_" + std::to_string(::getpid()) + ".db3";
  const std::string copy_path = bag_path + ".alone.db3";
  const std::string log = bag_path + ".log";
  run::ChildProcess recorder(
      "record",
      {std::string(MAPUNC_BIN_DIR) + "/mapunc", "record", "--topics", "mapunc/tracks", "--out",
       bag_path, "--domain-id", std::to_string(kKillDomain), "--dds-profiles", dds.profiles_file},
      log);
  Participant participant(dds, "record_kill_test");
  auto writer = participant.CreateWriter<msg::TrackedObjects>(kTracksTopic);
  ASSERT_TRUE(writer->WaitForMatch(1, std::chrono::seconds(30)));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  for (int i = 0; i < 300; ++i) {
    msg::TrackedObjects t;
    t.header().stamp_ns(1'000'000'000LL + i);
    t.header().frame_id("global");
    ASSERT_TRUE(writer->Write(t));
    if (i % 20 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Wait until the recorder has committed what it received (a reader sees
  // committed rows only), then a little longer so nothing is mid-commit.
  int64_t committed = 0;
  for (int tries = 0; tries < 100; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    int64_t now = 0;
    try {
      BagReader peek(bag_path);
      now = peek.Count(kTracksTopic);
    } catch (const std::exception&) {
    }
    if (now > 0 && now == committed) break;  // stable over two polls (>= 2 s flush period below)
    committed = now;
    if (now > 0) std::this_thread::sleep_for(std::chrono::milliseconds(2200));
  }
  ASSERT_GT(committed, 0);
  recorder.Signal(SIGKILL);
  ASSERT_TRUE(recorder.WaitFor(std::chrono::seconds(10)).has_value());
  // The .db3 alone, as someone copying "the recording" would take it.
  std::filesystem::copy_file(bag_path, copy_path,
                             std::filesystem::copy_options::overwrite_existing);
  BagReader alone(copy_path);
  EXPECT_EQ(alone.Count(kTracksTopic), committed);
  for (const std::string& p : {bag_path, copy_path})
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((p + suffix).c_str());
  std::remove(log.c_str());
}

TEST(RecordCommandTest, UnknownTopicStopsWithItsName) {
  const std::string log =
      ::testing::TempDir() + "/record_bad_" + std::to_string(::getpid()) + ".log";
  run::ChildProcess recorder(
      "record",
      {std::string(MAPUNC_BIN_DIR) + "/mapunc", "record", "--topics", "mapunc/nope", "--out",
       ::testing::TempDir() + "/never.db3", "--domain-id", std::to_string(kDomain)},
      log);
  const auto status = recorder.WaitFor(std::chrono::seconds(30));
  ASSERT_TRUE(status.has_value());
  EXPECT_FALSE(status->Success());
  FILE* f = std::fopen(log.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char buf[512] = {0};
  const size_t n = std::fread(buf, 1, sizeof(buf) - 1, f);
  std::fclose(f);
  EXPECT_NE(std::string(buf, n).find("mapunc/nope"), std::string::npos) << buf;
  std::remove(log.c_str());
}

}  // namespace
}  // namespace mapunc::dds
