// JPEG to gray through libjpeg(-turbo) directly, as cv::imdecode would
// (same library, same settings: gray output, scaled IDCT), except that a
// libjpeg *warning* fails the decode. libjpeg decodes a file whose scan data
// is corrupt between intact markers with only a warning ("Corrupt JPEG data:
// bad Huffman code") and fills the rest with grey; cv::imdecode drops the
// warning, so such a frame used to be mapped as if it were fine.
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace mapunc::mapping {

/// Decodes `data` to CV_8UC1 at 1/`reduction` (1, 2, 4 or 8) of its size.
/// Returns an empty Mat and sets `error` on an error or any warning.
cv::Mat DecodeJpegGray(const uint8_t* data, size_t size, int reduction, std::string* error);

}  // namespace mapunc::mapping
