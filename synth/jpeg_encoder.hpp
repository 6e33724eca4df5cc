// JPEG encoding of generated camera images with libjpeg(-turbo) directly:
// BGR rows go in as they are (no colour-order copy) and the output buffer is
// reused across images. With the library's defaults (baseline, 4:2:0, islow
// DCT, standard Huffman tables) the bytes equal cv::imencode(".jpg") at the
// same quality.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

namespace mapunc::synth {

class JpegEncoder {
 public:
  explicit JpegEncoder(int quality);
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  /// Encodes an 8-bit BGR image; the returned bytes stay valid until the next
  /// call. Throws std::runtime_error when libjpeg reports an error.
  const std::vector<uint8_t>& Encode(const cv::Mat& bgr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mapunc::synth
