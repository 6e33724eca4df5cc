// A camera rig that disagrees badly with the one in use: a focal length or
// principal point off by more than 10 %, an image size changed, or a camera
// moved by more than 0.5 m or turned by more than 10 degrees. Such a rig
// ("focal lengths halved") is more likely a bug upstream than a
// recalibration; mapping with it would place every marking wrongly.
//
// What the mapper does with one (RigGate): it keeps the rig in use, counts
// the new one as rejected ("rig_changed") and reports DEGRADED while it keeps
// coming; once the same new rig has arrived kConfirmations times in a row it
// is adopted (a deliberate change: the bridge re-sends its rig every second,
// so a real recalibration is taken within ~3 s), with a warning. Small
// changes and added or removed cameras are adopted at once.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/camera_model.hpp"

namespace mapunc::mapper_service {

/// How `next` disagrees badly with `current` (one line naming the camera and
/// the values), or "" when it does not.
std::string RigDisagreement(const std::vector<CameraCalibration>& current,
                            const std::vector<CameraCalibration>& next);

class RigGate {
 public:
  static constexpr int kConfirmations = 3;

  enum class Verdict { kSame, kAdopt, kRefuse };
  /// What to do with `next` given the rig in use (`current`, empty: none yet).
  /// kRefuse sets `why`.
  Verdict Judge(const std::vector<CameraCalibration>& current,
                const std::vector<CameraCalibration>& next, std::string* why);
  /// A changed rig is pending (refused, not yet confirmed).
  bool pending() const { return pending_.has_value(); }
  const std::string& pending_reason() const { return pending_reason_; }

 private:
  std::optional<std::vector<CameraCalibration>> pending_;
  int pending_count_ = 0;
  std::string pending_reason_;
};

}  // namespace mapunc::mapper_service
