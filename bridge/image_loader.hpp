// Loading recorded camera images for publication. The file is read straight
// into the caller's buffer (the outgoing message's payload) — at --rate 0 this
// read is the main cost. A JPEG is checked for its start and end markers (a
// truncated file lacks the end marker); bgr8 output decodes it and checks the
// size the table promises. Failures are results, not exceptions: the replay
// reports, counts and skips the image.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mapunc::bridge {

enum class ImageStatus { kOk, kMissing, kUnreadable, kTooLarge, kCorrupt, kWrongSize };
const char* ImageStatusName(ImageStatus s);  // "missing", "too_large", ...

struct [[nodiscard]] ImageResult {
  ImageStatus status = ImageStatus::kOk;
  std::string message;  // names the file and what is wrong
  bool ok() const { return status == ImageStatus::kOk; }
};

/// Reads the whole file into `buffer` (resized to the file size). Fails when
/// missing, unreadable, larger than max_bytes, or (for jpeg) without SOI/EOI.
ImageResult ReadImageFile(const std::string& path, const std::string& fileformat, size_t max_bytes,
                          std::vector<uint8_t>& buffer);

/// Decodes an encoded image to packed bgr8 of the expected size into `bgr`.
ImageResult DecodeToBgr8(const std::vector<uint8_t>& encoded, const std::string& path, int width,
                         int height, size_t max_bytes, std::vector<uint8_t>& bgr);

/// True if the bytes look like a complete JPEG (SOI at the start, EOI near the end).
bool LooksLikeCompleteJpeg(const uint8_t* data, size_t size);

}  // namespace mapunc::bridge
