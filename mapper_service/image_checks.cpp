#include "mapper_service/image_checks.hpp"

#include "common/jpeg_header.hpp"

namespace mapunc::mapper_service {

std::string JpegHeaderMismatch(const std::vector<uint8_t>& jpeg, const CameraCalibration& cal) {
  JpegHeader header;
  std::string error;
  if (!ReadJpegHeader(jpeg.data(), jpeg.size(), &header, &error)) return error;
  if (header.width != cal.width || header.height != cal.height)
    return "JPEG header says " + std::to_string(header.width) + "x" +
           std::to_string(header.height) + ", the camera rig says " + std::to_string(cal.width) +
           "x" + std::to_string(cal.height);
  return "";
}

}  // namespace mapunc::mapper_service
