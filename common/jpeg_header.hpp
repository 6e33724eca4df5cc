// What a JPEG says about itself before anything is decoded: its frame size
// and components, read from the markers up to the first start-of-frame. A
// decoder allocates what the header claims, so a 378-byte file claiming
// 30000 x 30000 pixels costs 900 MB and most of a second; checking the claim
// against the camera's calibration first costs microseconds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace mapunc {

struct JpegHeader {
  int width = 0;
  int height = 0;
  int components = 0;  // 1 gray, 3 YCbCr, 4 CMYK
  bool progressive = false;
};

/// Reads the header of `data`; false with `error` set when it is not a JPEG,
/// its markers are malformed or end before a start-of-frame.
[[nodiscard]] bool ReadJpegHeader(const uint8_t* data, size_t size, JpegHeader* header,
                                  std::string* error);

}  // namespace mapunc
