#include "bridge/faulting_sink.hpp"

#include <cmath>

#include "common/bad_samples.hpp"
#include "dds/bad_samples.hpp"

namespace mapunc::bridge {

int64_t FaultingSink::Offset() {
  return static_cast<int64_t>(std::llround(control_.Current().stamp_offset_s * 1e9));
}

bool FaultingSink::PublishRig(const std::vector<CameraCalibration>& rig, int64_t stamp_ns) {
  return inner_.PublishRig(rig, stamp_ns + Offset());
}

ImageResult FaultingSink::PublishImage(const drive::CameraFrame& frame, int64_t stamp_ns) {
  if (control_.Dropped(frame.camera_index)) {
    ++images_dropped_;  // as if the camera had stopped: nothing sent, nothing to report
    return {};
  }
  return inner_.PublishImage(frame, stamp_ns + Offset());
}

bool FaultingSink::PublishEgo(const EgoState& ego) {
  EgoState e = ego;
  e.stamp_ns += Offset();
  return inner_.PublishEgo(e);
}

bool FaultingSink::PublishTracks(const TrackedObjects& tracks) {
  TrackedObjects t = tracks;
  t.stamp_ns += Offset();
  return inner_.PublishTracks(t);
}

bool FaultingSink::PublishMap(const VectorMap& map) {
  VectorMap m = map;
  const int64_t off = Offset();
  m.stamp_ns += off;
  for (auto& s : m.input_stamps_ns) s += off;
  return inner_.PublishMap(m);
}

bool FaultingSink::WaitForAnswer(int64_t tick_ns, int64_t last_image_ns,
                                 std::chrono::nanoseconds timeout) {
  const int64_t off = Offset();
  return inner_.WaitForAnswer(tick_ns + off, last_image_ns > 0 ? last_image_ns + off : 0, timeout);
}

void FaultingSink::TamperImage(std::vector<uint8_t>& jpeg) {
  // A recorded file without the part the case rewrites is spoilt another way:
  // a corrupt window never sends a good image.
  if (auto c = ParseBadImageCase(control_.Current().corrupt_images))
    if (!MakeBadJpeg(*c, jpeg)) MakeBadJpeg(BadImageCase::kNotJpeg, jpeg);
}

void FaultingSink::TamperTracks(msg::TrackedObjects& tracks) {
  if (auto c = ParseBadTracksCase(control_.Current().corrupt_tracks))
    dds::MakeBadTracks(*c, &tracks);
}

}  // namespace mapunc::bridge
