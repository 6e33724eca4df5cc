// Groups camera frames into time-synchronised sets as they arrive, so a set
// is mapped the moment its last camera is in rather than on a timer.
//
// A set ("round") opens with its first frame and collects one frame per rig
// camera. It closes when
//   * every rig camera is in (the normal case: the six cameras of one sweep
//     are exposed within ~45 ms of each other),
//   * a frame arrives more than max_skew after the round's first one (the next
//     sweep has begun; a camera that did not deliver is left out), or
//   * set_wait has passed on the wall clock since the round opened (a dead
//     camera at the end of a stream, or a paused lockstep replay).
// Closed sets are decimated to the publication rate by their reference stamp
// (the newest camera's): one set per 1/rate slot, so 12 Hz cameras give maps at
// 10 Hz on average. A frame older than its camera's last used frame, or a
// straggler of a round already closed, is dropped and counted. Ego poses are
// buffered and interpolated at every exposure and at the reference for
// ego-motion compensation. No DDS here: the node feeds it.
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

struct AssemblerOptions {
  double max_skew_ms = 60.0;      // cameras of a set lie within this of its first camera
  double set_wait_ms = 100.0;     // wall time an incomplete set waits for missing cameras
  double ego_max_age_ms = 200.0;  // ego state farther than this from the set: flagged
  double rate_hz = 10.0;          // at most one set per 1/rate slot of reference stamps
};

struct AssembledSet {
  mapping::CameraSet set;
  std::vector<std::string> missing;  // rig channels not in the set (absent, late or corrupt)
  bool ego_ok = false;               // ego pose known close enough to the reference
  double decode_ms = 0.0;            // decode time of the set's frames, spent as they arrived
};

struct AssemblerCounters {
  uint64_t sets_closed = 0;
  uint64_t sets_skipped_for_rate = 0;  // a set of a rate slot that already had one
  uint64_t sets_superseded = 0;        // a newer set closed before this one was taken
  uint64_t frames_late = 0;            // older than what its camera already delivered
};

/// The frames of one sweep, collected until the set closes (internal).
struct CameraRound {
  std::map<std::string, mapping::CameraFrame> frames;  // emptied when taken
  bool taken = false;
  int64_t first_stamp_ns = 0;
  int64_t opened_wall_ns = 0;
  double decode_ms = 0.0;
};

class CameraSetAssembler {
 public:
  explicit CameraSetAssembler(const AssemblerOptions& options);

  void SetRig(const std::vector<CameraCalibration>& rig);
  bool HasRig() const { return !rig_.empty(); }
  const std::vector<CameraCalibration>& rig() const { return rig_; }
  const CameraCalibration* Calibration(const std::string& channel) const;

  /// Adds a frame (`image` decoded at the mapper's working scale, or `jpeg`)
  /// received at wall time `wall_ns`. False when the channel is not in the rig.
  bool AddImage(const std::string& channel, int64_t stamp_ns, int64_t wall_ns,
                mapping::CameraFrame frame, double decode_ms = 0.0);
  /// False when the pose is dropped: stamped at or (less than a replay
  /// restart) before the newest one.
  bool AddEgoPose(int64_t stamp_ns, const Pose2& pose);

  /// The newest closed set not yet taken whose rate slot is free, if any.
  /// Closes the open set first when set_wait has passed at `wall_now_ns`.
  std::optional<AssembledSet> TakeReady(int64_t wall_now_ns);
  /// Wall time at which the open set times out (nullopt: no open set).
  std::optional<int64_t> OpenSetDeadline() const;

  /// Ego pose interpolated at t (clamped to the buffer ends within ego_max_age).
  std::optional<Pose2> EgoPoseAt(int64_t t_ns) const;
  const AssemblerCounters& counters() const { return counters_; }

 private:
  void CloseOpenRound();
  void Reset();

  AssemblerOptions options_;
  int64_t max_skew_ns_, set_wait_ns_, ego_max_age_ns_, slot_ns_;
  std::vector<CameraCalibration> rig_;
  std::optional<CameraRound> open_;
  std::deque<CameraRound> closed_;
  std::map<std::string, int64_t> last_used_stamp_;  // per channel, of closed rounds
  int64_t last_slot_ = INT64_MIN;
  std::deque<std::pair<int64_t, Pose2>> ego_;  // ascending stamps
  AssemblerCounters counters_;
};

}  // namespace mapunc::mapper_service
