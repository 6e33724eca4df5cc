#include "recording/mcap_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "recording/crc32.hpp"
#include "recording/mcap_format.hpp"

namespace mapunc {
namespace {

using mcap::ByteWriter;

// Opens a record (opcode, length placeholder); Close() patches the length.
class Record {
 public:
  Record(std::vector<uint8_t>* out, uint8_t opcode) : w_(out) {
    w_.U8(opcode);
    length_at_ = w_.size();
    w_.U64(0);
  }
  ByteWriter& w() { return w_; }
  void Close() { w_.PatchU64(length_at_, w_.size() - length_at_ - 8); }

 private:
  ByteWriter w_;
  size_t length_at_;
};

void StringMap(ByteWriter& w, const std::map<std::string, std::string>& m) {
  const size_t at = w.size();
  w.U32(0);
  for (const auto& [k, v] : m) {
    w.Str(k);
    w.Str(v);
  }
  w.PatchU32(at, static_cast<uint32_t>(w.size() - at - 4));
}

}  // namespace

McapWriter::McapWriter(const std::string& path, const std::string& library, size_t chunk_bytes)
    : path_(path), chunk_bytes_(chunk_bytes), data_crc_(kCrc32Init) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_)
    throw std::runtime_error("recording " + path + ": cannot create: " + std::strerror(errno));
  std::vector<uint8_t> head(mcap::kMagic, mcap::kMagic + 8);
  Record r(&head, mcap::kHeader);
  r.w().Str("");  // profile: none of the well-known ones (ros1, ros2)
  r.w().Str(library);
  r.Close();
  Append(head);
  if (!ok_) {
    std::fclose(file_);
    file_ = nullptr;
    throw std::runtime_error("recording " + path + ": cannot write the header");
  }
}

McapWriter::~McapWriter() { Close(); }

void McapWriter::Append(const std::vector<uint8_t>& bytes) {
  if (!file_ || bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    if (ok_)
      std::fprintf(stderr, "recording %s: write failed: %s\n", path_.c_str(), std::strerror(errno));
    ok_ = false;
  }
  data_crc_ = Crc32Update(data_crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
}

uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                               const std::string& data) {
  const uint16_t id = static_cast<uint16_t>(schema_records_.size() + 1);  // 0 means "no schema"
  std::vector<uint8_t> rec;
  Record r(&rec, mcap::kSchema);
  r.w().U16(id);
  r.w().Str(name);
  r.w().Str(encoding);
  r.w().Str(data);  // uint32-prefixed bytes, same layout as a string
  r.Close();
  // Outside chunks, before every chunk that holds its channels' messages.
  Append(rec);
  schema_records_.push_back(std::move(rec));
  return id;
}

uint16_t McapWriter::AddChannel(const std::string& topic, uint16_t schema_id,
                                const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata) {
  const uint16_t id = static_cast<uint16_t>(channel_records_.size() + 1);
  std::vector<uint8_t> rec;
  Record r(&rec, mcap::kChannel);
  r.w().U16(id);
  r.w().U16(schema_id);
  r.w().Str(topic);
  r.w().Str(message_encoding);
  StringMap(r.w(), metadata);
  r.Close();
  Append(rec);
  channel_records_.push_back(std::move(rec));
  sequence_[id] = 0;
  channel_counts_[id] = 0;
  return id;
}

bool McapWriter::Write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                       const uint8_t* data, size_t size) {
  auto seq = sequence_.find(channel_id);
  if (!file_ || !ok_ || seq == sequence_.end()) return false;
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  Record r(&chunk_, mcap::kMessage);
  r.w().U16(channel_id);
  r.w().U32(++seq->second);
  r.w().U64(log_time_ns);
  r.w().U64(publish_time_ns);
  r.w().Bytes(data, size);
  r.Close();
  ++channel_counts_[channel_id];
  ++message_count_;
  chunk_start_ = std::min(chunk_start_, log_time_ns);
  chunk_end_ = std::max(chunk_end_, log_time_ns);
  start_time_ = std::min(start_time_, log_time_ns);
  end_time_ = std::max(end_time_, log_time_ns);
  if (chunk_.size() >= chunk_bytes_) WriteChunk();
  return ok_;
}

void McapWriter::WriteChunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci{};
  ci.start_time = chunk_start_;
  ci.end_time = chunk_end_;
  ci.offset = offset_;
  ci.records_size = chunk_.size();
  std::vector<uint8_t> rec;
  rec.reserve(chunk_.size() + 64);
  Record r(&rec, mcap::kChunk);
  r.w().U64(chunk_start_);
  r.w().U64(chunk_end_);
  r.w().U64(chunk_.size());                        // uncompressed size
  r.w().U32(Crc32(chunk_.data(), chunk_.size()));  // uncompressed CRC
  r.w().Str("");                                   // no compression
  r.w().U64(chunk_.size());
  r.w().Bytes(chunk_.data(), chunk_.size());
  r.Close();
  ci.length = rec.size();
  Append(rec);
  // One message index per channel, right after the chunk, entries in log-time order.
  const uint64_t index_start = offset_;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<uint8_t> idx;
    Record m(&idx, mcap::kMessageIndex);
    m.w().U16(channel);
    m.w().U32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      m.w().U64(t);
      m.w().U64(off);
    }
    m.Close();
    ci.index_offsets[channel] = offset_;
    Append(idx);
  }
  ci.index_length = offset_ - index_start;
  chunks_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  chunk_start_ = UINT64_MAX;
  chunk_end_ = 0;
}

void McapWriter::Flush() {
  if (!file_) return;
  WriteChunk();
  if (std::fflush(file_) != 0) ok_ = false;
}

std::vector<uint8_t> McapWriter::Summary(uint64_t summary_start) const {
  std::vector<uint8_t> out;
  struct Group {
    uint8_t opcode;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](uint8_t opcode, auto&& body) {
    const size_t at = out.size();
    body();
    if (out.size() > at) groups.push_back({opcode, summary_start + at, out.size() - at});
  };
  group(mcap::kSchema, [&] {
    for (const auto& s : schema_records_) out.insert(out.end(), s.begin(), s.end());
  });
  group(mcap::kChannel, [&] {
    for (const auto& c : channel_records_) out.insert(out.end(), c.begin(), c.end());
  });
  group(mcap::kStatistics, [&] {
    Record r(&out, mcap::kStatistics);
    ByteWriter& w = r.w();
    w.U64(message_count_);
    w.U16(static_cast<uint16_t>(schema_records_.size()));
    w.U32(static_cast<uint32_t>(channel_records_.size()));
    w.U32(0);  // attachments
    w.U32(0);  // metadata
    w.U32(static_cast<uint32_t>(chunks_.size()));
    w.U64(message_count_ ? start_time_ : 0);
    w.U64(message_count_ ? end_time_ : 0);
    w.U32(static_cast<uint32_t>(channel_counts_.size() * 10));
    for (const auto& [id, n] : channel_counts_) {
      w.U16(id);
      w.U64(n);
    }
    r.Close();
  });
  group(mcap::kChunkIndex, [&] {
    for (const auto& c : chunks_) {
      Record r(&out, mcap::kChunkIndex);
      ByteWriter& w = r.w();
      w.U64(c.start_time);
      w.U64(c.end_time);
      w.U64(c.offset);
      w.U64(c.length);
      w.U32(static_cast<uint32_t>(c.index_offsets.size() * 10));
      for (const auto& [id, off] : c.index_offsets) {
        w.U16(id);
        w.U64(off);
      }
      w.U64(c.index_length);
      w.Str("");
      w.U64(c.records_size);  // compressed size = uncompressed size
      w.U64(c.records_size);
      r.Close();
    }
  });
  // Summary offsets, then the footer (CRC from the summary start through
  // the footer's summary_offset_start field).
  const uint64_t offsets_start = summary_start + out.size();
  for (const auto& g : groups) {
    Record r(&out, mcap::kSummaryOffset);
    r.w().U8(g.opcode);
    r.w().U64(g.start);
    r.w().U64(g.length);
    r.Close();
  }
  ByteWriter w(&out);
  w.U8(mcap::kFooter);
  w.U64(20);
  w.U64(summary_start);
  w.U64(offsets_start);
  w.U32(Crc32(out.data(), out.size()));
  w.Bytes(mcap::kMagic, 8);
  return out;
}

bool McapWriter::Close() {
  if (!file_) return ok_;
  WriteChunk();
  std::vector<uint8_t> end;
  ByteWriter w(&end);
  w.U8(mcap::kDataEnd);
  w.U64(4);
  w.U32(Crc32Final(data_crc_));
  Append(end);
  Append(Summary(offset_));
  if (std::fclose(file_) != 0) ok_ = false;
  file_ = nullptr;
  if (!ok_) std::fprintf(stderr, "recording %s: incomplete (a write failed)\n", path_.c_str());
  return ok_;
}

}  // namespace mapunc
