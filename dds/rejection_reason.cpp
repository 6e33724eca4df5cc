#include "dds/rejection_reason.hpp"

#include <utility>

namespace mapunc::dds {

std::string RejectionReason(const std::string& why) {
  const auto has = [&](const char* s) { return why.find(s) != std::string::npos; };
  // Most specific first: a reason text may mention several things (a rig
  // reason names "fx_px: is NaN"; the stamp check names header.stamp_ns).
  static const std::pair<const char*, const char*> kRules[] = {
      {"stamp_ns: ", "stamp_implausible"},
      {"late or repeated", "stamp_order"},
      {"at or before its camera's last", "stamp_order"},
      {"out of order", "stamp_order"},
      {"camera rig changed", "rig_changed"},
      {"is NaN", "non_finite"},
      {"is infinite", "non_finite"},
      {"is not finite", "non_finite"},
      {"non-finite", "non_finite"},
      {"implausibly large", "implausible"},
      {"exceed the bound", "over_bound"},
      {"JPEG header says", "jpeg_size"},
      {"decoded JPEG is", "jpeg_size"},
      {"calibration says", "jpeg_size"},
      {"corrupt JPEG", "corrupt_jpeg"},
      {"truncated JPEG", "corrupt_jpeg"},
      {"could not be decoded", "corrupt_jpeg"},
      {"JPEG", "not_jpeg"},  // "not a JPEG", "empty JPEG", marker errors
      {"bgr8 payload", "jpeg_size"},
      {"unsupported encoding", "bad_encoding"},
      {"on the topic of", "wrong_camera"},
      {"not in the camera rig", "wrong_camera"},
      {"unknown object class", "unknown_enum"},
      {"unknown map class", "unknown_enum"},
      {"frame_id", "wrong_frame"},
      {"appears twice", "duplicate_id"},
      {"listed twice", "duplicate_id"},
      {"_px", "bad_intrinsics"},
      {"needs at least", "bad_length"},
      {" values for ", "bad_length"},
      {"is empty", "bad_length"},
      {"stamps where", "bad_length"},
      {"is outside [", "out_of_range"},
      {"negative Laplace", "out_of_range"},
      {"unit quaternion", "out_of_range"},
      {"sum to", "out_of_range"},
      {"must be positive", "out_of_range"},
      {"not a step", "out_of_range"},
      {"disagrees with", "out_of_range"},
  };
  for (const auto& [text, key] : kRules)
    if (has(text)) return key;
  return "other";
}

}  // namespace mapunc::dds
