#include "recording/recording_file.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "recording/mcap_reader.hpp"

namespace mapunc {
namespace {

bool Wanted(const std::vector<std::string>& topics, const std::string& name) {
  return topics.empty() || std::find(topics.begin(), topics.end(), name) != topics.end();
}

void Count(RecordedTopic& t, int64_t time_ns) {
  if (t.messages++ == 0) t.first_ns = time_ns;
  t.first_ns = std::min(t.first_ns, time_ns);
  t.last_ns = std::max(t.last_ns, time_ns);
}

}  // namespace

const char* RecordingFormatName(RecordingFormat f) {
  return f == RecordingFormat::kMcap ? "mcap" : "sqlite3 bag";
}

RecordingFormat DetectRecordingFormat(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("recording " + path + ": cannot open (missing or unreadable)");
  char head[16] = {0};
  const size_t n = std::fread(head, 1, sizeof(head), f);
  std::fclose(f);
  if (n == sizeof(head) && std::memcmp(head, "SQLite format 3\0", 16) == 0)
    return RecordingFormat::kSqliteBag;
  if (IsMcapFile(path)) return RecordingFormat::kMcap;
  throw std::runtime_error("recording " + path +
                           ": neither an SQLite bag nor an MCAP file (unknown first bytes)");
}

RecordingInfo InspectRecording(const std::string& path) {
  RecordingInfo info;
  info.format = DetectRecordingFormat(path);
  std::map<std::string, size_t> index;  // topic name -> position in info.topics
  if (info.format == RecordingFormat::kSqliteBag) {
    BagReader bag(path);
    for (const BagTopic& t : bag.Topics()) {
      index[t.name] = info.topics.size();
      info.topics.push_back({t.name, t.type, t.serialization_format, "", {}, 0, 0, 0});
    }
    bag.ForEach(
        "", [&](const BagMessage& m) { Count(info.topics[index.at(m.topic)], m.receive_time_ns); });
  } else {
    McapReader mcap(path);
    std::map<uint16_t, RecordedTopic> counted;  // per channel id
    mcap.ForEach([&](const McapChannel& c, const McapMessage& m) {
      Count(counted[c.id], static_cast<int64_t>(m.log_time_ns));
    });
    // Channels in id order, those without messages included.
    std::vector<RecordedTopic> ordered;
    for (const auto& [id, c] : mcap.channels()) {
      RecordedTopic t = counted[id];
      t.name = c.topic;
      t.encoding = c.message_encoding;
      t.metadata = c.metadata;
      if (auto s = mcap.schemas().find(c.schema_id); s != mcap.schemas().end()) {
        t.type = s->second.name;
        t.schema_encoding = s->second.encoding;
      }
      ordered.push_back(std::move(t));
    }
    info.topics = std::move(ordered);
    info.complete = mcap.complete();
  }
  for (const auto& t : info.topics) {
    if (t.messages == 0) continue;
    info.start_ns = info.messages == 0 ? t.first_ns : std::min(info.start_ns, t.first_ns);
    info.end_ns = info.messages == 0 ? t.last_ns : std::max(info.end_ns, t.last_ns);
    info.messages += t.messages;
  }
  return info;
}

void ForEachRecordedMessage(const std::string& path, const std::vector<std::string>& topics,
                            const std::function<void(const BagMessage&)>& fn) {
  if (DetectRecordingFormat(path) == RecordingFormat::kSqliteBag) {
    BagReader bag(path);
    bag.ForEach("", [&](const BagMessage& m) {
      if (Wanted(topics, m.topic)) fn(m);
    });
    return;
  }
  McapReader mcap(path);
  BagMessage out;
  mcap.ForEach([&](const McapChannel& c, const McapMessage& m) {
    if (!Wanted(topics, c.topic)) return;
    out.topic = c.topic;
    out.receive_time_ns = static_cast<int64_t>(m.log_time_ns);
    out.source_stamp_ns = 0;
    out.data.assign(m.data, m.data + m.size);
    fn(out);
  });
}

}  // namespace mapunc
