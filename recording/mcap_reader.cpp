#include "recording/mcap_reader.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "recording/crc32.hpp"
#include "recording/mcap_format.hpp"

namespace mapunc {
namespace {

using FilePtr = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

FilePtr Open(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw std::runtime_error("recording " + path + ": cannot open: " + std::strerror(errno));
  return f;
}

bool ReadExactly(std::FILE* f, void* out, size_t n) { return std::fread(out, 1, n, f) == n; }

// The largest record mapunc accepts (a chunk of camera images stays far below).
constexpr uint64_t kMaxRecord = 1ull << 32;

}  // namespace

bool IsMcapFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  uint8_t magic[8];
  const bool ok = ReadExactly(f, magic, 8) && std::memcmp(magic, mcap::kMagic, 8) == 0;
  std::fclose(f);
  return ok;
}

McapReader::McapReader(const std::string& path) : path_(path) {
  FilePtr f = Open(path);
  uint8_t magic[8];
  if (!ReadExactly(f.get(), magic, 8) || std::memcmp(magic, mcap::kMagic, 8) != 0)
    throw std::runtime_error("recording " + path + ": not an MCAP file (no MCAP magic)");
  uint8_t head[9];
  if (!ReadExactly(f.get(), head, 9) || head[0] != mcap::kHeader)
    throw std::runtime_error("recording " + path + ": no MCAP header record after the magic");
  mcap::ByteReader len(head + 1, 8);
  const uint64_t n = len.U64();
  if (n > 1 << 20) throw std::runtime_error("recording " + path + ": implausible header length");
  std::vector<uint8_t> content(n);
  if (!ReadExactly(f.get(), content.data(), n))
    throw std::runtime_error("recording " + path + ": truncated header");
  try {
    mcap::ByteReader r(content.data(), content.size());
    profile_ = r.Str();
    library_ = r.Str();
  } catch (const mcap::FormatError& e) {
    throw std::runtime_error("recording " + path + ": header: " + e.what());
  }
}

void McapReader::ForEach(const std::function<void(const McapChannel&, const McapMessage&)>& fn) {
  FilePtr f = Open(path_);
  complete_ = false;
  in_summary_ = false;
  std::vector<uint8_t> buf;
  // Skip the magic; the header is read again like any record.
  std::fseek(f.get(), 8, SEEK_SET);
  for (;;) {
    uint8_t head[9];
    if (!ReadExactly(f.get(), head, 9)) return;  // ended without a footer: incomplete
    mcap::ByteReader len(head + 1, 8);
    const uint64_t n = len.U64();
    if (n > kMaxRecord)
      throw std::runtime_error("recording " + path_ + ": record of " + std::to_string(n) +
                               " bytes (opcode " + std::to_string(head[0]) + ")");
    buf.resize(n);
    if (n > 0 && !ReadExactly(f.get(), buf.data(), n)) return;  // last record cut short
    if (head[0] == mcap::kFooter) {
      uint8_t magic[8];
      complete_ = ReadExactly(f.get(), magic, 8) && std::memcmp(magic, mcap::kMagic, 8) == 0;
      return;
    }
    try {
      Record(head[0], buf.data(), buf.size(), fn);
    } catch (const mcap::FormatError& e) {
      throw std::runtime_error("recording " + path_ + ": record opcode " + std::to_string(head[0]) +
                               ": " + e.what());
    }
  }
}

void McapReader::Record(uint8_t opcode, const uint8_t* p, size_t n,
                        const std::function<void(const McapChannel&, const McapMessage&)>& fn) {
  mcap::ByteReader r(p, n);
  switch (opcode) {
    case mcap::kSchema: {
      McapSchema s;
      s.id = r.U16();
      s.name = r.Str();
      s.encoding = r.Str();
      s.data = r.Str();
      schemas_[s.id] = std::move(s);
      break;
    }
    case mcap::kChannel: {
      McapChannel c;
      c.id = r.U16();
      c.schema_id = r.U16();
      c.topic = r.Str();
      c.message_encoding = r.Str();
      const uint32_t map_len = r.U32();
      mcap::ByteReader m(r.Take(map_len), map_len);
      while (m.left() > 0) {
        std::string k = m.Str();
        c.metadata[k] = m.Str();
      }
      channels_[c.id] = std::move(c);
      break;
    }
    case mcap::kMessage: {
      if (in_summary_) break;
      McapMessage msg;
      msg.channel_id = r.U16();
      msg.sequence = r.U32();
      msg.log_time_ns = r.U64();
      msg.publish_time_ns = r.U64();
      msg.size = r.left();
      msg.data = r.Take(msg.size);
      auto c = channels_.find(msg.channel_id);
      if (c == channels_.end())
        throw mcap::FormatError("message on channel " + std::to_string(msg.channel_id) +
                                " before that channel's record");
      fn(c->second, msg);
      break;
    }
    case mcap::kChunk: {
      r.U64();  // message start time
      r.U64();  // message end time
      const uint64_t uncompressed_size = r.U64();
      const uint32_t crc = r.U32();
      const std::string compression = r.Str();
      const uint64_t size = r.U64();
      const uint8_t* records = r.Take(size);
      if (!compression.empty())
        throw std::runtime_error("recording " + path_ + ": chunk compressed with '" + compression +
                                 "', which mapunc does not read (only " +
                                 "uncompressed chunks, as mapunc writes them)");
      if (uncompressed_size != size) throw mcap::FormatError("chunk sizes disagree");
      if (crc != 0 && Crc32(records, size) != crc) throw mcap::FormatError("chunk CRC mismatch");
      mcap::ByteReader inner(records, size);
      while (inner.left() > 0) {
        const uint8_t op = inner.U8();
        const uint64_t len = inner.U64();
        if (len > inner.left()) throw mcap::FormatError("record inside a chunk runs past it");
        Record(op, inner.Take(len), len, fn);
      }
      break;
    }
    case mcap::kDataEnd:
      in_summary_ = true;  // the summary repeats schemas and channels; no messages follow
      break;
    default:
      break;  // header, indexes, statistics, metadata, attachments: not needed here
  }
}

}  // namespace mapunc
