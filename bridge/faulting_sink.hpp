// A ReplaySink in front of the real one that plays the faults of a
// FaultControl (bridge/fault_control.hpp): a dropped camera's images are not
// sent, images and tracks are made bad, and every stamp (images, rig, ego,
// tracks, map) is shifted by the same offset, as a jumping clock would. The
// replay itself (order, pacing, loop offsets) is untouched, so turning a fault
// off restores the stream exactly. Bad samples are made where the DDS sink
// writes them, after its contract check (which would refuse NaN tracks): it
// asks TamperImage and TamperTracks.
#pragma once

#include <cstdint>
#include <vector>

#include "bridge/fault_control.hpp"
#include "bridge/replay_sink.hpp"
#include "dds/msg_types.hpp"

namespace mapunc::bridge {

class FaultingSink : public ReplaySink {
 public:
  FaultingSink(ReplaySink& inner, FaultControl& control) : inner_(inner), control_(control) {}

  bool PublishRig(const std::vector<CameraCalibration>& rig, int64_t stamp_ns) override;
  ImageResult PublishImage(const drive::CameraFrame& frame, int64_t stamp_ns) override;
  bool PublishEgo(const EgoState& ego) override;
  bool PublishTracks(const TrackedObjects& tracks) override;
  bool PublishMap(const VectorMap& map) override;
  bool WaitForAnswer(int64_t tick_ns, int64_t last_image_ns,
                     std::chrono::nanoseconds timeout) override;
  void Poll(const ReplaySummary& summary) override { inner_.Poll(summary); }

  /// Makes the JPEG about to be sent bad while a corrupt_images fault is on.
  void TamperImage(std::vector<uint8_t>& jpeg);
  /// Makes the tracks about to be sent bad while a corrupt_tracks fault is on.
  void TamperTracks(msg::TrackedObjects& tracks);
  uint64_t images_dropped() const { return images_dropped_; }

 private:
  int64_t Offset();

  ReplaySink& inner_;
  FaultControl& control_;
  uint64_t images_dropped_ = 0;
};

}  // namespace mapunc::bridge
