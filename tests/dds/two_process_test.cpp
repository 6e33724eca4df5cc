// Map delivery between two processes on private domains: this test process
// reads, tests/dds/test_map_writer.cpp (spawned) writes.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <string>
#include <thread>

#include "dds/participant.hpp"
#include "tests/dds/subprocess.hpp"
#include "tests/dds/test_maps.hpp"

namespace mapunc::dds {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::Subprocess;

const std::string kWriter = std::string(MAPUNC_BIN_DIR) + "/test_map_writer";

DdsOptions Domain(int id) {
  DdsOptions o = LocalDdsOptions();
  o.domain_id = id;
  o.profiles_file = std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml";
  return o;
}

std::vector<std::string> WriterArgs(int domain, std::vector<std::string> more) {
  std::vector<std::string> a = {"--domain-id", std::to_string(domain), "--dds-profiles",
                                std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml"};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// Takes samples until `n` arrived or the (generous) timeout passes.
std::vector<msg::ProbVectorMap> Collect(Reader<msg::ProbVectorMap>& reader, Inbox& inbox, size_t n,
                                        seconds timeout) {
  std::vector<msg::ProbVectorMap> got;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (got.size() < n && std::chrono::steady_clock::now() < end) {
    inbox.WaitFor(milliseconds(100));
    while (auto m = reader.Take()) got.push_back(std::move(*m));
  }
  return got;
}

template <class F>
bool WaitUntil(F done, seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return true;
}

TEST(TwoProcessMapTest, ReaderReceivesEveryMapWithItsContent) {
  constexpr int kDomain = 11;
  constexpr int kCount = 20;
  Participant participant(Domain(kDomain), "map_reader_test");
  Inbox inbox;
  auto reader = participant.CreateReader<msg::ProbVectorMap>(kMapTopic, &inbox, kCount);
  Subprocess writer(kWriter, WriterArgs(kDomain, {"--count", std::to_string(kCount), "--rate-hz",
                                                  "10", "--wait-readers", "1", "--linger-s", "2"}));
  ASSERT_TRUE(writer.started());

  const auto maps = Collect(*reader, inbox, kCount, seconds(60));
  ASSERT_EQ(maps.size(), static_cast<size_t>(kCount));
  for (size_t k = 0; k < maps.size(); ++k) {
    EXPECT_EQ(testing::TestMapIndex(maps[k]), static_cast<int64_t>(k)) << "map " << k;
    EXPECT_TRUE(testing::SameContentAsTestMap(maps[k], static_cast<uint32_t>(k))) << "map " << k;
    EXPECT_EQ(maps[k].header().seq(), k + 1) << "writer fills seq 1, 2, ...";
    EXPECT_GT(maps[k].header().publish_time_ns(), 0);
    EXPECT_EQ(std::string(maps[k].header().producer().c_str()), "test_map_writer");
  }
  EXPECT_EQ(writer.Wait(seconds(30)), 0);
  EXPECT_EQ(reader->Stats().received, static_cast<uint64_t>(kCount));
  EXPECT_EQ(reader->Stats().dropped_queue_full, 0u);
}

TEST(TwoProcessMapTest, LateJoiningReaderGetsTheLatestMapAtOnce) {
  constexpr int kDomain = 12;
  Subprocess writer(kWriter, WriterArgs(kDomain, {"--count", "3", "--rate-hz", "20",
                                                  "--wait-readers", "0", "--linger-s", "60"}));
  ASSERT_TRUE(writer.started());
  // The writer has published all its maps and is silent before the reader exists.
  ASSERT_TRUE(writer.WaitForLine("published 3", milliseconds(30000)));

  Participant participant(Domain(kDomain), "late_reader_test");
  Inbox inbox;
  auto reader = participant.CreateReader<msg::ProbVectorMap>(kMapTopic, &inbox);
  const auto maps = Collect(*reader, inbox, 1, seconds(30));
  ASSERT_EQ(maps.size(), 1u) << "no transient-local map for a late joiner";
  // Depth 1: only the latest map is kept for late joiners.
  EXPECT_EQ(testing::TestMapIndex(maps[0]), 2);
  EXPECT_TRUE(testing::SameContentAsTestMap(maps[0], 2));
  EXPECT_EQ(reader->Queued(), 0u);
  writer.Stop();
}

TEST(TwoProcessMapTest, DeadlineMissIsCountedWhenTheWriterStops) {
  constexpr int kDomain = 13;
  Participant participant(Domain(kDomain), "deadline_reader_test");
  Inbox inbox;
  auto reader = participant.CreateReader<msg::ProbVectorMap>(kMapTopic, &inbox, 16);
  Subprocess writer(kWriter, WriterArgs(kDomain, {"--count", "5", "--rate-hz", "10",
                                                  "--wait-readers", "1", "--linger-s", "60"}));
  ASSERT_TRUE(writer.started());
  ASSERT_EQ(Collect(*reader, inbox, 5, seconds(60)).size(), 5u);
  // The writer is alive but silent now; the map deadline (250 ms) must expire.
  const auto end = std::chrono::steady_clock::now() + seconds(30);
  while (reader->Stats().deadline_misses == 0 && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(milliseconds(50));
  EXPECT_GT(reader->Stats().deadline_misses, 0u);
  EXPECT_EQ(reader->Matched(), 1u) << "the writer is still there: a deadline miss, not a loss";
  EXPECT_GE(reader->Stats().liveliness_changes, 1u) << "the writer became alive on matching";
  writer.Stop();
  // A writer that exits cleanly is unmatched (no lease expiry needed).
  ASSERT_TRUE(WaitUntil([&] { return reader->Matched() == 0; }, seconds(30)));
  EXPECT_EQ(reader->Stats().alive_writers, 0u);
}

TEST(TwoProcessMapTest, CrashedWriterShowsAsALivelinessChange) {
  constexpr int kDomain = 19;
  Participant participant(Domain(kDomain), "liveliness_reader_test");
  Inbox inbox;
  auto reader = participant.CreateReader<msg::ProbVectorMap>(kMapTopic, &inbox, 16);
  Subprocess writer(kWriter, WriterArgs(kDomain, {"--count", "3", "--rate-hz", "10",
                                                  "--wait-readers", "1", "--linger-s", "60"}));
  ASSERT_TRUE(writer.started());
  ASSERT_EQ(Collect(*reader, inbox, 3, seconds(60)).size(), 3u);
  ASSERT_TRUE(WaitUntil([&] { return reader->Stats().alive_writers == 1; }, seconds(30)));
  const uint64_t changes = reader->Stats().liveliness_changes;
  writer.Kill();  // no unmatching message: only the liveliness lease can tell
  ASSERT_TRUE(WaitUntil([&] { return reader->Stats().alive_writers == 0; }, seconds(30)))
      << "the killed writer is still considered alive";
  EXPECT_GT(reader->Stats().liveliness_changes, changes);
}

TEST(TwoProcessMapTest, WriterCountsOfferedDeadlineMisses) {
  Participant participant(Domain(14), "offered_deadline_test");  // 13 has a map reader
  auto writer = participant.CreateWriter<msg::ProbVectorMap>(kMapTopic);
  msg::ProbVectorMap m = testing::MakeTestMap(0);
  ASSERT_TRUE(writer->Write(m));
  // Silent from now on: the offered map deadline (250 ms) expires.
  ASSERT_TRUE(WaitUntil([&] { return writer->Stats().deadline_misses > 0; }, seconds(30)));
}

}  // namespace
}  // namespace mapunc::dds
