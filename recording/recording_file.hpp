// Either kind of mapunc recording, for the tools that only need topics and
// bytes (`mapunc bag info|play`): the SQLite bag (recording/bag.hpp) or MCAP
// (recording/mcap_writer.hpp), told apart by their first bytes, not by name.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "recording/bag.hpp"

namespace mapunc {

enum class RecordingFormat { kSqliteBag, kMcap };
const char* RecordingFormatName(RecordingFormat f);  // "sqlite3 bag", "mcap"

/// The format of the file at `path`; throws std::runtime_error naming it when
/// it is neither an SQLite database nor an MCAP file, or cannot be read.
RecordingFormat DetectRecordingFormat(const std::string& path);

struct RecordedTopic {
  std::string name;
  std::string type;                             // IDL scoped name (MCAP: the schema name)
  std::string encoding;                         // "cdr"
  std::string schema_encoding;                  // MCAP: "omgidl"; bag: ""
  std::map<std::string, std::string> metadata;  // MCAP channel metadata (QoS); bag: empty
  int64_t messages = 0;
  int64_t first_ns = 0, last_ns = 0;  // receive (log) times of the first and last message
};

struct RecordingInfo {
  RecordingFormat format = RecordingFormat::kSqliteBag;
  std::vector<RecordedTopic> topics;  // in the order the file declares them
  int64_t messages = 0;
  int64_t start_ns = 0, end_ns = 0;  // first and last receive time over every topic
  bool complete = true;              // MCAP: footer present (false: recorder was killed)
  double DurationS() const { return messages > 1 ? (end_ns - start_ns) / 1e9 : 0.0; }
};

/// Reads the whole file once (every message is counted, none kept).
RecordingInfo InspectRecording(const std::string& path);

/// Every message of `topics` (all when empty), in file order — receive-time
/// order for a bag, the recorder's write order for MCAP (per topic in
/// receive-time order). BagMessage.source_stamp_ns is 0 for MCAP (the stamp
/// is in the data). Throws std::runtime_error naming the file when it is malformed.
void ForEachRecordedMessage(const std::string& path, const std::vector<std::string>& topics,
                            const std::function<void(const BagMessage&)>& fn);

}  // namespace mapunc
