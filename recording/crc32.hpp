// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320: the zlib one), which
// MCAP uses for its chunk, data-section and summary checksums. Incremental:
// Crc32Update(Crc32Update(kCrc32Init, a), b) then Crc32Final.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mapunc {

constexpr uint32_t kCrc32Init = 0xFFFFFFFFu;
uint32_t Crc32Update(uint32_t state, const uint8_t* data, size_t size);
inline uint32_t Crc32Final(uint32_t state) { return state ^ 0xFFFFFFFFu; }
inline uint32_t Crc32(const uint8_t* data, size_t size) {
  return Crc32Final(Crc32Update(kCrc32Init, data, size));
}

}  // namespace mapunc
