#include "run/live_recorder.hpp"

#include <iterator>

#include "common/camera_model.hpp"
#include "common/time.hpp"
#include "dds/msg_text.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::run {

LiveRecorder::LiveRecorder(const RunOptions& o, const std::string& bag_path)
    : bag_(bag_path),
      mcap_(dds::McapPathBeside(bag_path)),
      participant_(RunParticipantOptions(o), "mapunc_run"),
      mono_to_wall_(WallNowNs() - MonoNowNs()) {
  recorder_ = std::make_unique<dds::BagRecorder>(
      participant_, bag_,
      std::vector<std::string>{dds::kMapTopic, dds::kPredictionsTopic, dds::kHealthTopic,
                               dds::kTracksTopic, dds::kEgoStateTopic},
      1024, &mcap_);
  for (int c = 0; c < kNumCameras; ++c)
    cameras_.push_back(participant_.CreateReader<msg::CameraImage>(
        dds::CameraImageTopic(kCameraChannels[c]), nullptr, 64));
  health_ = participant_.CreateReader<msg::ServiceHealth>(dds::kHealthTopic, nullptr, 64);
}

void LiveRecorder::Poll(std::chrono::milliseconds timeout) {
  recorder_->Poll(timeout);
  for (int c = 0; c < kNumCameras; ++c)
    while (auto r = cameras_[c]->TakeReceived()) {
      CameraArrival a;
      a.channel = c;
      a.stamp_ns = r->sample.header().stamp_ns();
      a.publish_ns = r->sample.header().publish_time_ns();
      a.receive_ns = r->receive_mono_ns + mono_to_wall_;
      a.seq = r->sample.header().seq();
      a.producer = r->sample.header().producer().to_string();
      camera_arrivals_.push_back(std::move(a));
    }
  while (auto h = health_->Take()) {
    LatestHealth& l = health_by_service_[h->service().to_string()];
    l.state = dds::HealthStateName(h->state());
    l.p50_ms = h->latency_p50_ms();
    l.p99_ms = h->latency_p99_ms();
    l.outputs = h->outputs_published();
    l.last_error = h->last_error().to_string();
  }
}

uint64_t LiveRecorder::Written(const std::string& topic) const {
  for (const auto& s : recorder_->Stats())
    if (s.topic == topic) return s.written;
  return 0;
}

uint64_t LiveRecorder::Matched(const std::string& topic) const {
  for (const auto& s : recorder_->Stats())
    if (s.topic == topic) return s.matched;
  return 0;
}

std::vector<uint64_t> LiveRecorder::BridgeTopicsMatched() const {
  std::vector<uint64_t> n = {Matched(dds::kTracksTopic), Matched(dds::kEgoStateTopic)};
  for (const auto& c : cameras_) n.push_back(c->Matched());
  return n;
}

std::map<std::string, uint64_t> LiveRecorder::Dropped() const {
  std::map<std::string, uint64_t> dropped;
  for (const auto& st : recorder_->Stats())
    dropped[st.topic] = st.dropped_queue_full + st.write_failures + st.samples_lost;
  for (int c = 0; c < kNumCameras && c < static_cast<int>(cameras_.size()); ++c) {
    const dds::EndpointStats s = cameras_[c]->Stats();
    dropped[dds::CameraImageTopic(kCameraChannels[c])] = s.dropped_queue_full + s.samples_lost;
  }
  return dropped;
}

void LiveRecorder::Finish() {
  Poll(std::chrono::milliseconds(0));
  recorder_.reset();
  bag_.Flush();
  mcap_.Close();
}

}  // namespace mapunc::run
