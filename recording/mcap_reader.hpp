// Reads MCAP files in file order (no index needed): schemas, channels and
// every message, inside uncompressed chunks or outside chunks. Enough for
// mapunc's own MCAP recordings (`mapunc bag info|play`) and for files from
// other writers whose chunks are not compressed. A file that ends before its
// footer (a recorder that was killed) is read up to its last complete record
// and reported as incomplete. Core library: bytes only.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mapunc {

struct McapSchema {
  uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};

struct McapChannel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  const uint8_t* data = nullptr;  // valid during the callback only
  size_t size = 0;
};

class McapReader {
 public:
  /// Opens `path` and checks the magic and header; throws std::runtime_error naming it.
  explicit McapReader(const std::string& path);

  /// Reads the whole data section, calling `fn` for every message in file
  /// order (its channel already known). Throws std::runtime_error naming the
  /// file for a malformed record, a CRC mismatch or a compressed chunk.
  void ForEach(const std::function<void(const McapChannel&, const McapMessage&)>& fn);

  /// After ForEach: everything the file declared.
  const std::map<uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<uint16_t, McapChannel>& channels() const { return channels_; }
  /// After ForEach: true when the file ended with its footer and magic.
  bool complete() const { return complete_; }
  const std::string& library() const { return library_; }
  const std::string& profile() const { return profile_; }

 private:
  void Record(uint8_t opcode, const uint8_t* p, size_t n,
              const std::function<void(const McapChannel&, const McapMessage&)>& fn);

  std::string path_;
  std::string library_, profile_;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  bool complete_ = false;
  bool in_summary_ = false;
};

/// True if the file at `path` starts with the MCAP magic.
bool IsMcapFile(const std::string& path);

}  // namespace mapunc
