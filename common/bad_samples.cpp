#include "common/bad_samples.hpp"

#include <algorithm>

namespace mapunc {
namespace {

template <class E>
std::optional<E> ByName(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<E>(it - names.begin());
}

// The entropy-coded data of the first scan: after the start-of-scan header, up
// to the end-of-image marker.
bool ScanData(const std::vector<uint8_t>& j, size_t* begin, size_t* end) {
  for (size_t i = 2; i + 4 <= j.size();) {
    if (j[i] != 0xFF) return false;
    if (j[i + 1] == 0xDA) {
      *begin = i + 2 + ((j[i + 2] << 8) | j[i + 3]);
      *end = j.size() >= 2 ? j.size() - 2 : 0;
      return *begin < *end;
    }
    i += 2 + ((j[i + 2] << 8) | j[i + 3]);
  }
  return false;
}

}  // namespace

const std::vector<std::string>& BadImageCaseNames() {
  static const std::vector<std::string> n = {"not_jpeg", "truncated", "huge_header",
                                             "corrupt_middle"};
  return n;
}

const std::vector<std::string>& BadTracksCaseNames() {
  static const std::vector<std::string> n = {"nan_position", "inf_velocity", "huge_position",
                                             "too_many_agents"};
  return n;
}

std::optional<BadImageCase> ParseBadImageCase(const std::string& name) {
  return ByName<BadImageCase>(BadImageCaseNames(), name);
}

std::optional<BadTracksCase> ParseBadTracksCase(const std::string& name) {
  return ByName<BadTracksCase>(BadTracksCaseNames(), name);
}

bool ClaimJpegFrameSize(std::vector<uint8_t>& j, int width, int height) {
  for (size_t i = 2; i + 9 < j.size();) {
    if (j[i] != 0xFF) return false;
    const uint8_t m = j[i + 1];
    if (m == 0xC0 || m == 0xC1 || m == 0xC2) {
      j[i + 5] = static_cast<uint8_t>(height >> 8);
      j[i + 6] = static_cast<uint8_t>(height & 255);
      j[i + 7] = static_cast<uint8_t>(width >> 8);
      j[i + 8] = static_cast<uint8_t>(width & 255);
      return true;
    }
    if (m == 0xDA) return false;
    i += 2 + ((j[i + 2] << 8) | j[i + 3]);
  }
  return false;
}

bool MakeBadJpeg(BadImageCase c, std::vector<uint8_t>& jpeg) {
  switch (c) {
    case BadImageCase::kNotJpeg:
      jpeg.assign(20000, 0x5A);
      return true;
    case BadImageCase::kTruncated:
      jpeg.resize(jpeg.size() / 2);
      return true;
    case BadImageCase::kHugeHeader:
      return ClaimJpegFrameSize(jpeg, 30000, 30000);
    case BadImageCase::kCorruptMiddle: {
      // The middle third of the scan replaced by a pattern that is no valid
      // Huffman stream; no 0xFF, so no new markers: the file still parses.
      size_t b = 0, e = 0;
      if (!ScanData(jpeg, &b, &e)) return false;
      const size_t from = b + (e - b) / 3, to = b + 2 * (e - b) / 3;
      for (size_t i = from; i < to; ++i) jpeg[i] = static_cast<uint8_t>(0xF0 | (i & 0x0E));
      return true;
    }
  }
  return false;
}

}  // namespace mapunc
