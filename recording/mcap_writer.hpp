// A small MCAP writer (https://mcap.dev/spec): schemas, channels and messages
// in uncompressed chunks, each followed by its message indexes, then a
// summary section (schemas, channels, statistics, chunk indexes, summary
// offsets), the footer and the closing magic — what Foxglove's indexed reader
// needs to open a file and seek in it. CRCs are written for every chunk, the
// data section and the summary.
//
// Durability: a chunk is written when it reaches `chunk_bytes` or on Flush(),
// so a process killed mid-recording leaves a file whose complete chunks a
// streaming MCAP reader (and mapunc's own McapReader) still reads; only the
// summary is missing. Close() (also from the destructor) completes the file.
// Core library: knows bytes, not IDL types.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace mapunc {

class McapWriter {
 public:
  /// Creates (or truncates) `path` and writes the magic and the header
  /// (profile "", library `library`). Throws std::runtime_error naming the file.
  McapWriter(const std::string& path, const std::string& library, size_t chunk_bytes = 1 << 20);
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A schema (e.g. encoding "omgidl", the IDL text as data); returns its id.
  uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A channel of `schema_id`'s messages; returns its id.
  uint16_t AddChannel(const std::string& topic, uint16_t schema_id,
                      const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata);
  /// Appends one message (sequence numbers count per channel from 1). False
  /// for an unknown channel, after Close(), or when the file cannot be written.
  [[nodiscard]] bool Write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                           const uint8_t* data, size_t size);
  /// Writes the open chunk and flushes the file.
  void Flush();
  /// Writes the open chunk, the summary, the footer and the magic; idempotent.
  /// False if some write failed (the error went to stderr).
  bool Close();

  const std::string& path() const { return path_; }
  uint64_t messages() const { return message_count_; }

 private:
  struct ChunkIndex {
    uint64_t start_time, end_time, offset, length, index_length, records_size;
    std::map<uint16_t, uint64_t> index_offsets;
  };
  void Append(const std::vector<uint8_t>& bytes);  // to the file, counting the data CRC
  void WriteChunk();
  std::vector<uint8_t> Summary(uint64_t summary_start) const;

  std::string path_;
  std::FILE* file_ = nullptr;
  bool ok_ = true;
  size_t chunk_bytes_;
  uint64_t offset_ = 0;  // bytes written so far
  uint32_t data_crc_;
  std::vector<std::vector<uint8_t>> schema_records_, channel_records_;
  std::map<uint16_t, uint32_t> sequence_;        // per channel: the last one written
  std::map<uint16_t, uint64_t> channel_counts_;  // per channel: messages
  uint64_t message_count_ = 0;
  uint64_t start_time_ = UINT64_MAX, end_time_ = 0;
  // The open chunk: its records, time span and, per channel, (log time, offset) of each message.
  std::vector<uint8_t> chunk_;
  uint64_t chunk_start_ = UINT64_MAX, chunk_end_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
};

}  // namespace mapunc
