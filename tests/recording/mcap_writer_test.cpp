// The MCAP writer and reader of recording/: what is written reads back byte
// for byte in order with its channel and times, across many chunks; a
// writer killed after a flush leaves a file whose flushed messages read back
// (reported incomplete); a corrupted chunk is reported, not read as data.
// (Foxglove's own readers check the same files: tests/dds/mcap_recording_test.cpp.)
#include "recording/mcap_writer.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "random_bytes.hpp"
#include "recording/crc32.hpp"
#include "recording/mcap_reader.hpp"

namespace mapunc {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/mapunc_mcap_" + std::to_string(::getpid()) + "_" + name + ".mcap";
}

struct Sent {
  uint16_t channel;
  uint64_t log_time, publish_time;
  std::vector<uint8_t> data;
};

using testing::RandomBytes;

TEST(Crc32Test, MatchesTheZlibCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const uint8_t*>(s.data()), s.size()), 0xCBF43926u);
  // Incremental equals one pass.
  uint32_t c = Crc32Update(kCrc32Init, reinterpret_cast<const uint8_t*>(s.data()), 4);
  c = Crc32Update(c, reinterpret_cast<const uint8_t*>(s.data()) + 4, 5);
  EXPECT_EQ(Crc32Final(c), 0xCBF43926u);
}

TEST(McapWriterTest, RoundTripIsByteIdenticalInOrderAcrossChunks) {
  const std::string path = TempPath("roundtrip");
  std::mt19937 rng(5);
  std::vector<Sent> sent;
  uint16_t map_channel = 0, health_channel = 0, empty_channel = 0;
  {
    McapWriter w(path, "mapunc test", 4096);  // small chunks: many of them
    const uint16_t s1 = w.AddSchema("mapunc::msg::ProbVectorMap", "omgidl", "struct A {};");
    const uint16_t s2 = w.AddSchema("mapunc::msg::ServiceHealth", "omgidl", "struct B {};");
    EXPECT_NE(s1, 0);  // 0 means "no schema" in MCAP
    EXPECT_NE(s1, s2);
    map_channel = w.AddChannel("mapunc/map", s1, "cdr", {{"qos_profile", "map"}, {"k", "v"}});
    health_channel = w.AddChannel("mapunc/health", s2, "cdr", {});
    empty_channel = w.AddChannel("mapunc/unused", s2, "cdr", {});
    for (int i = 0; i < 300; ++i) {
      Sent m;
      m.channel = i % 4 == 0 ? health_channel : map_channel;
      m.log_time = 1'000'000'000ull + i * 10'000'000ull;
      m.publish_time = m.log_time - 1000;
      m.data = RandomBytes(rng, 1 + (i * 37) % 900);
      ASSERT_TRUE(w.Write(m.channel, m.log_time, m.publish_time, m.data.data(), m.data.size()));
      sent.push_back(std::move(m));
    }
    EXPECT_FALSE(w.Write(99, 0, 0, nullptr, 0));  // unknown channel
    EXPECT_EQ(w.messages(), 300u);
    EXPECT_TRUE(w.Close());
  }
  McapReader r(path);
  EXPECT_EQ(r.library(), "mapunc test");
  size_t i = 0;
  std::map<uint16_t, uint32_t> last_seq;
  r.ForEach([&](const McapChannel& c, const McapMessage& m) {
    ASSERT_LT(i, sent.size());
    EXPECT_EQ(c.id, sent[i].channel) << i;
    EXPECT_EQ(m.log_time_ns, sent[i].log_time) << i;
    EXPECT_EQ(m.publish_time_ns, sent[i].publish_time) << i;
    EXPECT_EQ(std::vector<uint8_t>(m.data, m.data + m.size), sent[i].data) << i;
    EXPECT_EQ(m.sequence, last_seq[c.id] + 1) << "sequence counts per channel from 1";
    last_seq[c.id] = m.sequence;
    ++i;
  });
  EXPECT_EQ(i, sent.size());
  EXPECT_TRUE(r.complete());
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channels().at(map_channel).topic, "mapunc/map");
  EXPECT_EQ(r.channels().at(map_channel).message_encoding, "cdr");
  EXPECT_EQ(r.channels().at(map_channel).metadata.at("qos_profile"), "map");
  EXPECT_EQ(r.channels().at(map_channel).metadata.at("k"), "v");
  EXPECT_EQ(r.channels().at(empty_channel).topic, "mapunc/unused");
  const McapSchema& s = r.schemas().at(r.channels().at(health_channel).schema_id);
  EXPECT_EQ(s.name, "mapunc::msg::ServiceHealth");
  EXPECT_EQ(s.encoding, "omgidl");
  EXPECT_EQ(s.data, "struct B {};");
  std::remove(path.c_str());
}

TEST(McapWriterTest, AnEmptyRecordingIsAValidFile) {
  const std::string path = TempPath("empty");
  { McapWriter w(path, "mapunc test"); }  // closed by the destructor
  McapReader r(path);
  int n = 0;
  r.ForEach([&](const McapChannel&, const McapMessage&) { ++n; });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(r.complete());
  std::remove(path.c_str());
}

TEST(McapWriterTest, AWriterKilledAfterAFlushLeavesTheFlushedMessages) {
  const std::string path = TempPath("killed");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    McapWriter w(path, "mapunc test");
    const uint16_t ch = w.AddChannel("mapunc/tracks", w.AddSchema("T", "omgidl", "x"), "cdr", {});
    const uint8_t b[3] = {1, 2, 3};
    for (int i = 0; i < 50; ++i)
      if (!w.Write(ch, 100 + i, 100 + i, b, sizeof(b))) ::_exit(3);
    w.Flush();
    for (int i = 0; i < 10; ++i)  // buffered, never flushed
      if (!w.Write(ch, 200 + i, 200 + i, b, sizeof(b))) ::_exit(3);
    ::_exit(0);  // no destructor: as if killed
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  McapReader r(path);
  int n = 0;
  r.ForEach([&](const McapChannel& c, const McapMessage& m) {
    EXPECT_EQ(c.topic, "mapunc/tracks");
    EXPECT_EQ(m.log_time_ns, 100u + n);
    ++n;
  });
  EXPECT_EQ(n, 50);
  EXPECT_FALSE(r.complete());
  std::remove(path.c_str());
}

TEST(McapWriterTest, ACorruptedChunkIsReportedNamingTheFile) {
  const std::string path = TempPath("corrupt");
  {
    McapWriter w(path, "mapunc test");
    const uint16_t ch = w.AddChannel("mapunc/map", w.AddSchema("M", "omgidl", "x"), "cdr", {});
    std::vector<uint8_t> payload(2000, 0x5A);
    ASSERT_TRUE(w.Write(ch, 1, 1, payload.data(), payload.size()));
  }
  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  const size_t at = bytes.find(std::string(64, 0x5A));
  ASSERT_NE(at, std::string::npos);
  bytes[at + 10] = 0x5B;
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << bytes;
  }
  McapReader r(path);
  try {
    r.ForEach([](const McapChannel&, const McapMessage&) {});
    FAIL() << "a corrupted chunk was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(McapReaderTest, RefusesAFileThatIsNotMcap) {
  const std::string path = TempPath("text");
  {
    std::ofstream f(path);
    f << "not an mcap file at all\n";
  }
  EXPECT_FALSE(IsMcapFile(path));
  EXPECT_THROW(McapReader r(path), std::runtime_error);
  EXPECT_THROW(McapReader r(path + ".missing"), std::runtime_error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace mapunc
