#include "bridge/dds_sink.hpp"

#include <algorithm>
#include <functional>

#include "bridge/replay_summary.hpp"
#include "common/log.hpp"
#include "common/time.hpp"
#include "dds/adapters.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::bridge {

namespace {
constexpr const char* kService = "mapunc-bridge";
}

DdsSink::DdsSink(const BridgeOptions& options)
    : options_(options), participant_(options.dds, kService) {
  for (int c = 0; c < kNumCameras; ++c) {
    image_writers_[c] =
        participant_.CreateWriter<msg::CameraImage>(dds::CameraImageTopic(kCameraChannels[c]));
    image_msgs_[c] = std::make_unique<msg::CameraImage>();
    image_msgs_[c]->camera_id(kCameraChannels[c]);
    image_msgs_[c]->header().frame_id(std::string("camera:") + kCameraChannels[c]);
    image_msgs_[c]->header().producer(kService);
  }
  rig_writer_ = participant_.CreateWriter<msg::CameraRig>(dds::kCameraRigTopic);
  ego_writer_ = participant_.CreateWriter<msg::EgoState>(dds::kEgoStateTopic);
  tracks_writer_ = participant_.CreateWriter<msg::TrackedObjects>(dds::kTracksTopic);
  if (options.map_source == MapSource::kGroundTruth)
    map_writer_ = participant_.CreateWriter<msg::ProbVectorMap>(dds::kMapTopic);
  if (options.lockstep.enabled) {
    if (options.lockstep.topic == dds::kMapTopic)
      map_reader_ = participant_.CreateReader<msg::ProbVectorMap>(dds::kMapTopic, &inbox_, 64);
    else
      prediction_reader_ = participant_.CreateReader<msg::PredictedTrajectories>(
          dds::kPredictionsTopic, &inbox_, 64);
  }
  dds::HealthReporterOptions ho;
  ho.period = std::chrono::milliseconds(static_cast<int64_t>(options.health_period_s * 1000));
  ho.log_every = std::chrono::milliseconds(0);  // the progress output already informs
  health_ = std::make_unique<dds::HealthReporter>(participant_, kService, ho);
  health_->SetOutput(*tracks_writer_);
  if (prediction_reader_) health_->AddInput(*prediction_reader_);
  if (map_reader_) health_->AddInput(*map_reader_);
}

DdsSink::~DdsSink() = default;

bool DdsSink::WaitForSubscribers(double seconds) {
  if (seconds <= 0) return true;
  const int64_t deadline = MonoNowNs() + static_cast<int64_t>(seconds * 1e9);
  // Every camera, ego state and tracks have a reader; in lockstep the answer has a writer.
  std::vector<std::function<size_t()>> matched;
  for (auto& w : image_writers_) matched.push_back([&w] { return w->Matched(); });
  matched.push_back([this] { return ego_writer_->Matched(); });
  matched.push_back([this] { return tracks_writer_->Matched(); });
  if (prediction_reader_) matched.push_back([this] { return prediction_reader_->Matched(); });
  if (map_reader_) matched.push_back([this] { return map_reader_->Matched(); });
  for (const auto& m : matched) {
    while (m() == 0) {
      if (MonoNowNs() >= deadline || dds::ShutdownRequested()) return false;
      (void)dds::SleepUnlessShutdown(std::chrono::milliseconds(10));
    }
  }
  // One reader per topic is not every reader: other participants (a recorder
  // beside the predictor, say) may still be matching, and volatile topics
  // would lose their first samples for them. Start once no new match has
  // appeared for a while (or at the deadline).
  constexpr int64_t kSettleNs = 500'000'000;
  auto total = [&matched] {
    size_t n = 0;
    for (const auto& m : matched) n += m();
    return n;
  };
  size_t last = total();
  int64_t stable_since = MonoNowNs();
  while (MonoNowNs() - stable_since < kSettleNs && MonoNowNs() < deadline &&
         !dds::ShutdownRequested()) {
    (void)dds::SleepUnlessShutdown(std::chrono::milliseconds(20));
    const size_t now = total();
    if (now != last) {
      last = now;
      stable_since = MonoNowNs();
    }
  }
  return true;
}

bool DdsSink::WaitForAcknowledgments(double seconds) {
  // One deadline for all writers: each waits only for what is left of it.
  const int64_t deadline = MonoNowNs() + static_cast<int64_t>(seconds * 1e9);
  bool all = true;
  auto wait = [&](auto& writer) {
    if (!writer) return;
    const int64_t left = std::max<int64_t>(0, deadline - MonoNowNs());
    all = writer->WaitForAcknowledgments(std::chrono::nanoseconds(left)) && all;
  };
  for (auto& w : image_writers_) wait(w);
  wait(rig_writer_);
  wait(ego_writer_);
  wait(tracks_writer_);
  wait(map_writer_);
  return all;
}

bool DdsSink::PublishRig(const std::vector<CameraCalibration>& rig, int64_t stamp_ns) {
  msg::CameraRig m;
  const dds::Status s = dds::ToMsg(rig, stamp_ns, &m);
  if (!s.ok()) {
    LOG_WARN("bridge", "camera rig not published: " << s.error());
    health_->SetLastError("camera rig: " + s.error());
    return false;
  }
  m.header().producer(kService);
  return rig_writer_->Write(m);
}

ImageResult DdsSink::PublishImage(const drive::CameraFrame& f, int64_t stamp_ns) {
  msg::CameraImage& m = *image_msgs_[f.camera_index];
  std::vector<uint8_t>& payload = m.data();
  ImageResult r;
  const bool recorded_jpeg = f.fileformat == "jpg" || f.fileformat == "jpeg";
  if (options_.encoding == ImageEncoding::kJpeg && recorded_jpeg) {
    r = ReadImageFile(f.image_path, f.fileformat, dds::kMaxImageBytes, payload);
    if (r.ok() && tamper_) tamper_(payload);
    m.encoding("jpeg");
  } else {
    // bgr8 on request, or a recording that is not JPEG (the contract carries jpeg or bgr8).
    r = ReadImageFile(f.image_path, f.fileformat, 64u * 1024 * 1024, encoded_);
    if (r.ok())
      r = DecodeToBgr8(encoded_, f.image_path, f.width, f.height, dds::kMaxImageBytes, payload);
    m.encoding("bgr8");
  }
  if (!r.ok()) {
    health_->CountRejected(dds::CameraImageTopic(f.channel), r.message);
    return r;
  }
  m.header().stamp_ns(stamp_ns);
  m.width_px(static_cast<uint32_t>(f.width));
  m.height_px(static_cast<uint32_t>(f.height));
  if (!image_writers_[f.camera_index]->Write(m))
    return {ImageStatus::kUnreadable, f.image_path + ": the DDS writer refused the sample"};
  return r;
}

bool DdsSink::PublishEgo(const EgoState& ego) {
  msg::EgoState m;
  const dds::Status s = dds::ToMsg(ego, &m);
  if (!s.ok()) {
    LOG_WARN("bridge", "ego state at " << ego.stamp_ns << " not published: " << s.error());
    health_->SetLastError("ego state: " + s.error());
    return false;
  }
  m.header().producer(kService);
  return ego_writer_->Write(m);
}

bool DdsSink::PublishTracks(const TrackedObjects& tracks) {
  msg::TrackedObjects m;
  const dds::Status s = dds::ToMsg(tracks, &m);
  if (!s.ok()) {
    LOG_WARN("bridge", "tracks at " << tracks.stamp_ns << " not published: " << s.error());
    health_->SetLastError("tracks: " + s.error());
    return false;
  }
  m.header().producer(kService);
  if (tracks_tamper_) tracks_tamper_(m);
  return tracks_writer_->Write(m);
}

bool DdsSink::PublishMap(const VectorMap& map) {
  if (!map_writer_) return false;
  msg::ProbVectorMap m;
  const dds::Status s = dds::ToMsg(map, true, &m);
  if (!s.ok()) {
    LOG_WARN("bridge", "ground-truth map at " << map.stamp_ns << " not published: " << s.error());
    health_->SetLastError("map: " + s.error());
    return false;
  }
  return map_writer_->Write(m);
}

bool DdsSink::Answers(const msg::MessageHeader& h, int64_t tick_ns, int64_t last_image_ns) const {
  // Predictions carry [map stamp, tracks stamp]; a map carries its camera stamps.
  if (h.stamp_ns() >= tick_ns) return true;
  for (int64_t s : h.input_stamps_ns()) {
    if (s >= tick_ns) return true;
    if (last_image_ns > 0 && s >= last_image_ns) return true;
  }
  return false;
}

bool DdsSink::WaitForAnswer(int64_t tick_ns, int64_t last_image_ns,
                            std::chrono::nanoseconds timeout) {
  const int64_t deadline = MonoNowNs() + timeout.count();
  // Lockstep means nothing of this cycle is lost: ego state and the map are
  // depth 1, so the next cycle's sample would replace one still being repaired.
  (void)ego_writer_->WaitForAcknowledgments(timeout);
  if (map_writer_) (void)map_writer_->WaitForAcknowledgments(timeout);
  for (;;) {
    bool answered = false;
    if (prediction_reader_)
      while (auto p = prediction_reader_->Take())
        answered |= Answers(p->header(), tick_ns, last_image_ns);
    if (map_reader_)
      while (auto p = map_reader_->Take()) answered |= Answers(p->header(), tick_ns, last_image_ns);
    if (answered) return true;
    const int64_t left = deadline - MonoNowNs();
    if (left <= 0 || dds::ShutdownRequested()) return false;
    (void)inbox_.WaitFor(std::chrono::milliseconds(std::clamp<int64_t>(left / 1000000 + 1, 1, 50)));
  }
}

void DdsSink::Poll(const ReplaySummary& summary) {
  // The reporter publishes on its own thread; here only the replay's own view.
  const int64_t problems = static_cast<int64_t>(summary.lockstep_timeouts() + summary.skipped());
  const std::optional<bool> degraded = problem_hold_.Update(problems, MonoNowNs());
  if (degraded == true) {
    health_->SetState(dds::HealthState::kDegraded,
                      std::to_string(summary.skipped()) + " items skipped, " +
                          std::to_string(summary.lockstep_timeouts()) + " lockstep timeouts");
  } else if (degraded == false) {
    health_->SetState(dds::HealthState::kOk);
  }
}

}  // namespace mapunc::bridge
