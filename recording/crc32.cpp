#include "recording/crc32.hpp"

#include <array>

namespace mapunc {
namespace {

std::array<uint32_t, 256> MakeTable() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

}  // namespace

uint32_t Crc32Update(uint32_t state, const uint8_t* data, size_t size) {
  static const std::array<uint32_t, 256> table = MakeTable();
  for (size_t i = 0; i < size; ++i) state = table[(state ^ data[i]) & 0xFFu] ^ (state >> 8);
  return state;
}

}  // namespace mapunc
