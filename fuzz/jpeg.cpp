// The JPEG path of a camera frame: the header check (common/jpeg_header.hpp),
// then, for a header of at most 1024 x 1024 (the mapper refuses any size but
// the rig's before decoding), the decode that counts libjpeg warnings as
// corrupt (mapping/jpeg_decoder.hpp) at the reduction byte 0 picks.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/jpeg_header.hpp"
#include "fuzz/fuzz_check.hpp"
#include "mapping/jpeg_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int reduction = 1 << (data[0] % 4);
  const uint8_t* p = data + 1;
  const size_t n = size - 1;
  mapunc::JpegHeader h;
  std::string error;
  if (!mapunc::ReadJpegHeader(p, n, &h, &error)) {
    MAPUNC_FUZZ_CHECK(!error.empty(), "a refused header says why");
    return 0;
  }
  MAPUNC_FUZZ_CHECK(h.width > 0 && h.height > 0, "an accepted header has a size");
  if (h.width > 1024 || h.height > 1024) return 0;
  const cv::Mat img = mapunc::mapping::DecodeJpegGray(p, n, reduction, &error);
  if (img.empty()) {
    MAPUNC_FUZZ_CHECK(!error.empty(), "a refused image says why");
    return 0;
  }
  MAPUNC_FUZZ_CHECK(img.type() == CV_8UC1, "gray");
  MAPUNC_FUZZ_CHECK(img.cols == (h.width + reduction - 1) / reduction &&
                        img.rows == (h.height + reduction - 1) / reduction,
                    "the size the header claims, reduced");
  return 0;
}
