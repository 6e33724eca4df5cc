#include "recording/bag.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "random_bytes.hpp"

namespace mapunc {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/mapunc_bag_" + std::to_string(::getpid()) + "_" + name + ".db3";
}

using testing::RandomBytes;

TEST(BagTest, RoundTripIsByteIdenticalAndOrderedByReceiveTime) {
  const std::string path = TempPath("roundtrip");
  std::mt19937 rng(3);
  std::vector<BagMessage> written;
  {
    BagWriter writer(path);
    writer.AddTopic("mapunc/map", "mapunc::msg::ProbVectorMap");
    writer.AddTopic("mapunc/health", "mapunc::msg::ServiceHealth");
    writer.AddTopic("mapunc/map", "mapunc::msg::ProbVectorMap");  // repeated: ignored
    for (int i = 0; i < 500; ++i) {
      BagMessage m;
      m.topic = i % 5 == 0 ? "mapunc/health" : "mapunc/map";
      m.receive_time_ns = 1'000'000'000LL + i * 10'000'000LL;
      m.source_stamp_ns = 7'000'000'000LL + i;
      // Sizes from empty up to ~1 MB (an image), including bytes 0x00.
      const size_t n = i == 3 ? 0 : (i == 4 ? 1 << 20 : static_cast<size_t>(rng() % 3000));
      m.data = RandomBytes(rng, n);
      ASSERT_TRUE(writer.Write(m));
      written.push_back(std::move(m));
    }
  }
  BagReader reader(path);
  const auto topics = reader.Topics();
  ASSERT_EQ(topics.size(), 2u);
  EXPECT_EQ(topics[0].name, "mapunc/map");
  EXPECT_EQ(topics[0].type, "mapunc::msg::ProbVectorMap");
  EXPECT_EQ(topics[0].serialization_format, "cdr");
  EXPECT_EQ(reader.Count(""), 500);
  EXPECT_EQ(reader.Count("mapunc/health"), 100);
  EXPECT_EQ(reader.Count("mapunc/map"), 400);
  EXPECT_EQ(reader.Count("mapunc/none"), 0);

  size_t i = 0;
  reader.ForEach("", [&](const BagMessage& m) {
    ASSERT_LT(i, written.size());
    EXPECT_EQ(m.topic, written[i].topic);
    EXPECT_EQ(m.receive_time_ns, written[i].receive_time_ns);
    EXPECT_EQ(m.source_stamp_ns, written[i].source_stamp_ns);
    EXPECT_EQ(m.data, written[i].data) << "message " << i;
    ++i;
  });
  EXPECT_EQ(i, written.size());

  int64_t health = 0;
  reader.ForEach("mapunc/health", [&](const BagMessage& m) {
    EXPECT_EQ(m.topic, "mapunc/health");
    ++health;
  });
  EXPECT_EQ(health, 100);
  std::remove(path.c_str());
}

TEST(BagTest, ReadsInReceiveTimeOrderWhateverTheWriteOrder) {
  const std::string path = TempPath("order");
  {
    BagWriter writer(path);
    writer.AddTopic("a", "T");
    for (int64_t t : {30, 10, 20}) {
      BagMessage m{"a", t, t * 2, {static_cast<uint8_t>(t)}};
      ASSERT_TRUE(writer.Write(m));
    }
  }
  BagReader reader(path);
  std::vector<int64_t> times;
  reader.ForEach("a", [&](const BagMessage& m) { times.push_back(m.receive_time_ns); });
  EXPECT_EQ(times, (std::vector<int64_t>{10, 20, 30}));
  std::vector<int64_t> window;
  reader.ForEachInRange("", 15, 30,
                        [&](const BagMessage& m) { window.push_back(m.source_stamp_ns); });
  EXPECT_EQ(window, (std::vector<int64_t>{40}));
  std::remove(path.c_str());
}

TEST(BagTest, ARecordingMayBeTheFirstFileOfANewDirectory) {
  const std::string dir = TempPath("newdir") + ".d";
  const std::string path = dir + "/deeper/maps.db3";
  {
    BagWriter writer(path);
    writer.AddTopic("mapunc/map", "mapunc::msg::ProbVectorMap");
    EXPECT_TRUE(writer.Write({"mapunc/map", 1, 1, {1, 2, 3}}));
  }
  EXPECT_EQ(BagReader(path).Count("mapunc/map"), 1);
  // Where no directory can be made the error says so.
  try {
    BagWriter bad(path + "/under/a/file.db3");
    FAIL() << "a recording under a regular file was created";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create its directory"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(BagTest, WriteToUnknownTopicIsRejected) {
  const std::string path = TempPath("unknown");
  BagWriter writer(path);
  BagMessage m{"never/added", 1, 1, {1, 2, 3}};
  EXPECT_FALSE(writer.Write(m));
  std::remove(path.c_str());
}

TEST(BagTest, RecordingKilledMidWayKeepsEverythingFlushed) {
  const std::string path = TempPath("crash");
  constexpr int kFlushed = 137;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The recorder: writes, flushes, writes more, then dies without cleanup.
    BagWriter writer(path);
    writer.AddTopic("mapunc/predictions", "mapunc::msg::PredictedTrajectories");
    for (int i = 0; i < kFlushed; ++i) {
      BagMessage m{"mapunc/predictions", i, i, std::vector<uint8_t>(100, static_cast<uint8_t>(i))};
      if (!writer.Write(m)) ::_exit(3);
    }
    writer.Flush();
    for (int i = kFlushed; i < kFlushed + 50; ++i) {
      BagMessage m{"mapunc/predictions", i, i, std::vector<uint8_t>(100, static_cast<uint8_t>(i))};
      if (!writer.Write(m)) ::_exit(3);
    }
    ::_exit(0);  // no destructor: like a SIGKILL
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);

  BagReader reader(path);
  const int64_t n = reader.Count("mapunc/predictions");
  EXPECT_GE(n, kFlushed);
  EXPECT_LE(n, kFlushed + 50);
  int64_t seen = 0;
  reader.ForEach("mapunc/predictions", [&](const BagMessage& m) {
    EXPECT_EQ(m.receive_time_ns, seen);
    EXPECT_EQ(m.data, std::vector<uint8_t>(100, static_cast<uint8_t>(seen)));
    ++seen;
  });
  EXPECT_EQ(seen, n);
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
}

// The .db3 alone (copied without its -wal) holds every committed batch: each
// commit is checkpointed into it. Before, with SQLite's default
// autocheckpoint, a small recording lived in the WAL only and the copy was an
// empty database (no tables).
TEST(BagTest, KilledRecordingsDb3AloneHoldsEveryCommittedBatch) {
  const std::string path = TempPath("crash_alone");
  const std::string copy = TempPath("crash_alone_copy");
  constexpr int kFlushed = 137;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    BagWriter writer(path);
    writer.AddTopic("mapunc/map", "mapunc::msg::ProbVectorMap");
    for (int i = 0; i < kFlushed; ++i) {
      BagMessage m{"mapunc/map", i, i, std::vector<uint8_t>(100, static_cast<uint8_t>(i))};
      if (!writer.Write(m)) ::_exit(3);
    }
    writer.Flush();
    BagMessage uncommitted{"mapunc/map", 999, 999, std::vector<uint8_t>(100, 1)};
    if (!writer.Write(uncommitted)) ::_exit(3);
    ::_exit(0);  // no destructor: like a SIGKILL
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  // The .db3 alone, as someone copying "the recording" would take it.
  std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing);
  BagReader reader(copy);
  EXPECT_EQ(reader.Count("mapunc/map"), kFlushed);
  int64_t seen = 0;
  reader.ForEach("mapunc/map", [&](const BagMessage& m) {
    EXPECT_EQ(m.data, std::vector<uint8_t>(100, static_cast<uint8_t>(seen)));
    ++seen;
  });
  EXPECT_EQ(seen, kFlushed);
  for (const std::string& p : {path, copy})
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((p + suffix).c_str());
}

TEST(BagTest, OpeningSomethingElseFailsWithThePath) {
  const std::string missing = TempPath("missing");
  try {
    BagReader reader(missing);
    FAIL() << "opened a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
  const std::string junk = TempPath("junk");
  FILE* f = std::fopen(junk.c_str(), "w");
  std::fputs("this is not a database, just text long enough to be read as a header.....\n", f);
  std::fclose(f);
  EXPECT_THROW(BagReader reader(junk), std::runtime_error);
  std::remove(junk.c_str());
}

}  // namespace
}  // namespace mapunc
