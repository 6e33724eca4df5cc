#include "common/jpeg_header.hpp"

namespace mapunc {
namespace {

bool Fail(std::string* error, const std::string& why) {
  *error = why;
  return false;
}

int Be16(const uint8_t* p) { return (p[0] << 8) | p[1]; }

std::string Hex(uint8_t v) {
  static const char* const kDigits = "0123456789ABCDEF";
  return std::string("0x") + kDigits[v >> 4] + kDigits[v & 15];
}

}  // namespace

bool ReadJpegHeader(const uint8_t* data, size_t size, JpegHeader* header, std::string* error) {
  if (size < 4 || data[0] != 0xFF || data[1] != 0xD8)
    return Fail(error, "not a JPEG (no start-of-image marker, " + std::to_string(size) + " bytes)");
  size_t i = 2;
  while (i + 4 <= size) {
    if (data[i] != 0xFF)
      return Fail(error, "malformed JPEG: no marker at byte " + std::to_string(i));
    const uint8_t marker = data[i + 1];
    if (marker == 0xFF) {  // fill byte before a marker
      ++i;
      continue;
    }
    if (marker == 0xD8 || marker == 0xD9 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01)
      return Fail(error,
                  "malformed JPEG: marker " + Hex(marker) + " before the frame");
    const int length = Be16(data + i + 2);  // includes its own two bytes
    if (length < 2 || i + 2 + length > size)
      return Fail(error,
                  "malformed JPEG: segment at byte " + std::to_string(i) + " runs past the end");
    // Start-of-frame markers: C0..CF except C4 (DHT), C8 (JPG), CC (DAC).
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      if (length < 8) return Fail(error, "malformed JPEG: start-of-frame segment too short");
      const uint8_t* f = data + i + 4;
      header->height = Be16(f + 1);
      header->width = Be16(f + 3);
      header->components = f[5];
      header->progressive = marker == 0xC2 || marker == 0xC6 || marker == 0xCA || marker == 0xCE;
      if (header->width == 0 || header->height == 0)
        return Fail(error, "JPEG frame of " + std::to_string(header->width) + "x" +
                               std::to_string(header->height) + " pixels");
      if (length < 8 + 3 * header->components)
        return Fail(error, "malformed JPEG: start-of-frame lists fewer components than it says");
      return true;
    }
    if (marker == 0xDA) return Fail(error, "malformed JPEG: scan data before any start-of-frame");
    i += 2 + length;
  }
  return Fail(error, "truncated JPEG: no start-of-frame marker");
}

}  // namespace mapunc
