// The short key a rejected sample is counted under in health
// (InputRate.rejected_by_reason), derived from the reason text the adapters,
// image checks and stamp guards give. One place maps texts to keys so every
// service counts alike; the keys are a contract listed in docs/robustness.md.
#pragma once

#include <string>

namespace mapunc::dds {

/// "non_finite", "implausible", "out_of_range", "over_bound", "bad_length",
/// "unknown_enum", "wrong_frame", "duplicate_id", "wrong_camera",
/// "bad_encoding", "not_jpeg", "jpeg_size", "corrupt_jpeg", "bad_intrinsics",
/// "rig_changed", "stamp_implausible", "stamp_order", or "other".
std::string RejectionReason(const std::string& why);

}  // namespace mapunc::dds
