// The replay's DDS side: one participant ("mapunc-bridge"), a writer per
// camera and for the rig, ego state, tracks and (ground-truth) map, the
// lockstep reader, and the health reporter. Each camera's outgoing message is
// kept and reused, so an image file is read straight into its payload buffer.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>

#include "bridge/bridge_options.hpp"
#include "bridge/problem_hold.hpp"
#include "bridge/replay_sink.hpp"
#include "dds/health_reporter.hpp"
#include "dds/participant.hpp"

namespace mapunc::bridge {

class DdsSink : public ReplaySink {
 public:
  /// Throws DdsError at set-up (profiles file, domain, ...).
  explicit DdsSink(const BridgeOptions& options);
  ~DdsSink() override;

  /// Waits up to `seconds` (0: no wait) until every camera topic, ego state
  /// and tracks have a matched reader (and, in lockstep, the answer topic a
  /// writer). Returns whether they all matched.
  bool WaitForSubscribers(double seconds);
  /// After the last publication: waits up to `seconds` in all until every reliable
  /// reader has acknowledged what was written. A process that ends at once
  /// tears its writers down with the last samples still unrepaired (a
  /// recorder's last tracks). Best-effort readers are not waited for (the
  /// bridge's main lingers for them). False when some were still
  /// unacknowledged then.
  bool WaitForAcknowledgments(double seconds);

  bool PublishRig(const std::vector<CameraCalibration>& rig, int64_t stamp_ns) override;
  ImageResult PublishImage(const drive::CameraFrame& frame, int64_t stamp_ns) override;
  bool PublishEgo(const EgoState& ego) override;
  bool PublishTracks(const TrackedObjects& tracks) override;
  bool PublishMap(const VectorMap& map) override;
  bool WaitForAnswer(int64_t tick_ns, int64_t last_image_ns,
                     std::chrono::nanoseconds timeout) override;
  void Poll(const ReplaySummary& summary) override;
  /// Called with each recorded JPEG's bytes just before they are written (the
  /// soak's corrupt fault, bridge/faulting_sink.hpp).
  void SetImageTamper(std::function<void(std::vector<uint8_t>&)> tamper) {
    tamper_ = std::move(tamper);
  }
  /// Called on each tracks message after the contract check, before it is
  /// written: a fault can send what the contract would refuse (NaN tracks).
  void SetTracksTamper(std::function<void(msg::TrackedObjects&)> tamper) {
    tracks_tamper_ = std::move(tamper);
  }

 private:
  bool Answers(const msg::MessageHeader& h, int64_t tick_ns, int64_t last_image_ns) const;

  const BridgeOptions& options_;
  dds::Participant participant_;
  std::array<std::unique_ptr<dds::Writer<msg::CameraImage>>, kNumCameras> image_writers_;
  std::array<std::unique_ptr<msg::CameraImage>, kNumCameras> image_msgs_;
  std::vector<uint8_t> encoded_;  // bgr8 mode: the file before decoding
  std::unique_ptr<dds::Writer<msg::CameraRig>> rig_writer_;
  std::unique_ptr<dds::Writer<msg::EgoState>> ego_writer_;
  std::unique_ptr<dds::Writer<msg::TrackedObjects>> tracks_writer_;
  std::unique_ptr<dds::Writer<msg::ProbVectorMap>> map_writer_;
  dds::Inbox inbox_;
  std::unique_ptr<dds::Reader<msg::PredictedTrajectories>> prediction_reader_;
  std::unique_ptr<dds::Reader<msg::ProbVectorMap>> map_reader_;
  std::unique_ptr<dds::HealthReporter> health_;
  // DEGRADED for 5 s after the last skipped item or lockstep timeout.
  ProblemHold problem_hold_{5'000'000'000};
  std::function<void(std::vector<uint8_t>&)> tamper_;
  std::function<void(msg::TrackedObjects&)> tracks_tamper_;
};

}  // namespace mapunc::bridge
