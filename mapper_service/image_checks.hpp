// Checks of a received camera image that need no decode.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/camera_model.hpp"

namespace mapunc::mapper_service {

/// Why a JPEG cannot be this camera's image from its header alone (not a
/// JPEG, malformed markers, or a frame size other than the calibration's),
/// or "" when its header fits. Checked before any decode: a decoder allocates
/// what the header claims (a tiny file can claim 30000 x 30000 pixels).
std::string JpegHeaderMismatch(const std::vector<uint8_t>& jpeg, const CameraCalibration& cal);

}  // namespace mapunc::mapper_service
