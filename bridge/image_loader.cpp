#include "bridge/image_loader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <opencv2/imgcodecs.hpp>

namespace mapunc::bridge {

const char* ImageStatusName(ImageStatus s) {
  switch (s) {
    case ImageStatus::kOk:
      return "ok";
    case ImageStatus::kMissing:
      return "missing";
    case ImageStatus::kUnreadable:
      return "unreadable";
    case ImageStatus::kTooLarge:
      return "too_large";
    case ImageStatus::kCorrupt:
      return "corrupt";
    case ImageStatus::kWrongSize:
      return "wrong_size";
  }
  return "unknown";
}

bool LooksLikeCompleteJpeg(const uint8_t* d, size_t n) {
  if (n < 4 || d[0] != 0xFF || d[1] != 0xD8) return false;
  // EOI, allowing a little padding after it (FF D9 cannot occur in entropy-coded data).
  const size_t from = n > 64 ? n - 64 : 2;
  for (size_t i = n - 1; i > from; --i)
    if (d[i - 1] == 0xFF && d[i] == 0xD9) return true;
  return false;
}

ImageResult ReadImageFile(const std::string& path, const std::string& fileformat, size_t max_bytes,
                          std::vector<uint8_t>& buffer) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    buffer.clear();
    return {err == ENOENT ? ImageStatus::kMissing : ImageStatus::kUnreadable,
            path + ": " + std::strerror(err)};
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    buffer.clear();
    return {ImageStatus::kUnreadable, path + ": " + std::strerror(err)};
  }
  const size_t size = static_cast<size_t>(st.st_size);
  if (size > max_bytes) {
    ::close(fd);
    buffer.clear();
    return {ImageStatus::kTooLarge, path + ": " + std::to_string(size) +
                                        " bytes exceed the image payload bound of " +
                                        std::to_string(max_bytes)};
  }
  buffer.resize(size);
  size_t got = 0;
  while (got < size) {
    const ssize_t r = ::read(fd, buffer.data() + got, size - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += static_cast<size_t>(r);
  }
  ::close(fd);
  if (got != size) {
    buffer.clear();
    return {ImageStatus::kUnreadable, path + ": short read"};
  }
  const bool jpeg = fileformat == "jpg" || fileformat == "jpeg";
  if (jpeg && !LooksLikeCompleteJpeg(buffer.data(), buffer.size())) {
    buffer.clear();
    return {ImageStatus::kCorrupt,
            path + ": not a complete JPEG (missing start or end marker; truncated?)"};
  }
  if (size == 0) return {ImageStatus::kCorrupt, path + ": empty file"};
  return {};
}

ImageResult DecodeToBgr8(const std::vector<uint8_t>& encoded, const std::string& path, int width,
                         int height, size_t max_bytes, std::vector<uint8_t>& bgr) {
  const size_t need = static_cast<size_t>(width) * static_cast<size_t>(height) * 3;
  if (need > max_bytes)
    return {ImageStatus::kTooLarge, path + ": bgr8 " + std::to_string(width) + "x" +
                                        std::to_string(height) + " exceeds the payload bound"};
  cv::Mat img;
  try {
    img = cv::imdecode(
        cv::Mat(1, static_cast<int>(encoded.size()), CV_8UC1, const_cast<uint8_t*>(encoded.data())),
        cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return {ImageStatus::kCorrupt, path + ": cannot decode: " + e.what()};
  }
  if (img.empty()) return {ImageStatus::kCorrupt, path + ": cannot decode"};
  if (img.cols != width || img.rows != height)
    return {ImageStatus::kWrongSize, path + ": is " + std::to_string(img.cols) + "x" +
                                         std::to_string(img.rows) + " but the table says " +
                                         std::to_string(width) + "x" + std::to_string(height)};
  bgr.resize(need);
  for (int r = 0; r < img.rows; ++r)
    std::memcpy(bgr.data() + static_cast<size_t>(r) * width * 3, img.ptr(r),
                static_cast<size_t>(width) * 3);
  return {};
}

}  // namespace mapunc::bridge
