// Assembles time-synchronised camera sets from the latest frame of each
// camera: the newest camera stamp is the set's reference; a camera joins when
// its latest frame lies within max_skew of it, so a late or missing camera is
// left out rather than waited for. Ego poses are buffered and interpolated at
// every camera's exposure and at the reference, for ego-motion compensation.
// No DDS here: the node feeds it.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/camera_model.hpp"
#include "common/geometry.hpp"
#include "mapping/mapper_interface.hpp"

namespace mapunc::mapper_service {

struct AssembledSet {
  mapping::CameraSet set;
  std::vector<std::string> missing;  // rig channels not in the set (absent, late or stale)
  bool ego_ok = false;               // ego pose known close enough to the reference
};

class CameraSetAssembler {
 public:
  CameraSetAssembler(double max_skew_ms, double max_input_age_ms, double ego_max_age_ms);

  void SetRig(const std::vector<CameraCalibration>& rig);
  bool HasRig() const { return !rig_.empty(); }
  /// Keeps the frame as the channel's latest (older stamps than the kept one
  /// are ignored). False when the channel is not in the rig.
  bool AddImage(const std::string& channel, int64_t stamp_ns, std::vector<uint8_t> jpeg,
                cv::Mat decoded);
  void AddEgoPose(int64_t stamp_ns, const Pose2& pose);

  /// A set newer than the last one returned, if any camera frame arrived since.
  std::optional<AssembledSet> Assemble();

  /// Ego pose interpolated at t (clamped to the buffer ends within ego_max_age).
  std::optional<Pose2> EgoPoseAt(int64_t t_ns) const;

 private:
  struct Frame {
    int64_t stamp_ns = 0;
    std::vector<uint8_t> jpeg;
    cv::Mat decoded;
  };
  int64_t max_skew_ns_, max_age_ns_, ego_max_age_ns_;
  std::vector<CameraCalibration> rig_;
  std::map<std::string, Frame> latest_;
  std::deque<std::pair<int64_t, Pose2>> ego_;  // ascending stamps
  int64_t last_reference_ns_ = 0;
};

}  // namespace mapunc::mapper_service
