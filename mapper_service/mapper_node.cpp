#include "mapper_service/mapper_node.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>

#include "common/log.hpp"
#include "common/sd_notify.hpp"
#include "common/time.hpp"
#include "dds/adapters.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"
#include "mapper_service/image_checks.hpp"
#include "mapper_service/tracked_objects.hpp"
#include "mapping/bev_image.hpp"

namespace mapunc::mapper_service {
namespace {

constexpr const char* kComponent = "mapunc-mapper";

AssemblerOptions AssemblerOptionsOf(const ServiceOptions& s) {
  AssemblerOptions a;
  a.max_skew_ms = s.max_skew_ms;
  a.set_wait_ms = s.set_wait_ms;
  a.ego_max_age_ms = s.ego_max_age_ms;
  a.rate_hz = s.rate_hz;
  return a;
}

}  // namespace

MapperNode::MapperNode(const MapperServiceConfig& config)
    : config_(config),
      assembler_(AssemblerOptionsOf(config.service)),
      body_tilt_(config.mapper.bev.pose_tilt_window_s) {
  participant_ = std::make_unique<dds::Participant>(config_.dds, kComponent);
  for (int c = 0; c < kNumCameras; ++c)
    // Two queued frames per camera: a slow cycle drops the stale ones.
    images_[c] = participant_->CreateReader<msg::CameraImage>(
        dds::CameraImageTopic(kCameraChannels[c]), &inbox_, 2);
  rig_ = participant_->CreateReader<msg::CameraRig>(dds::kCameraRigTopic, &inbox_, 2);
  ego_ = participant_->CreateReader<msg::EgoState>(dds::kEgoStateTopic, &inbox_, 64);
  if (config_.mapper.bev.object_mask)
    tracks_ = participant_->CreateReader<msg::TrackedObjects>(dds::kTracksTopic, &inbox_, 4);
  map_writer_ = participant_->CreateWriter<msg::ProbVectorMap>(dds::kMapTopic);
  dds::HealthReporterOptions ho;
  ho.period =
      std::chrono::milliseconds(static_cast<int64_t>(config_.service.health_period_s * 1e3));
  health_ = std::make_unique<dds::HealthReporter>(*participant_, kComponent, ho);
  for (const auto& r : images_) health_->AddInput(*r);
  health_->AddInput(*rig_);
  health_->AddInput(*ego_);
  // Not a health input: the map needs no tracks (without them nothing is masked).
  health_->SetOutput(*map_writer_);
  health_->SetState(dds::HealthState::kDegraded, "waiting for the camera rig");
  mapper_ = mapping::CreateMapper(config_.mapper);
}

MapperNode::~MapperNode() = default;

NodeCounters MapperNode::counters() const {
  return {published_.load(), rejected_.load(), degraded_.load(), tilt_undone_.load()};
}

void MapperNode::Drain() {
  while (auto m = rig_->Take()) {
    std::vector<CameraCalibration> rig;
    const dds::Status st = dds::FromMsg(*m, &rig);
    if (!st.ok()) {
      health_->CountRejected(dds::kCameraRigTopic, st.error());
      continue;
    }
    std::string why;
    switch (rig_gate_.Judge(assembler_.rig(), rig, &why)) {
      case RigGate::Verdict::kSame:  // re-sent (bridge: every rig_period_s)
        break;
      case RigGate::Verdict::kRefuse:
        ++rejected_;
        health_->CountRejected(dds::kCameraRigTopic, why);
        break;
      case RigGate::Verdict::kAdopt:
        if (!why.empty())
          LOG_WARN(kComponent,
                   why << "; adopted: it came " << RigGate::kConfirmations << " times in a row");
        assembler_.SetRig(rig);
        LOG_INFO(kComponent, "camera rig with " << rig.size() << " cameras");
        break;
    }
  }
  while (auto m = ego_->Take()) {
    EgoState ego;
    const dds::Status st = dds::FromMsg(*m, &ego);
    if (!st.ok()) {
      health_->CountRejected(dds::kEgoStateTopic, st.error());
      continue;
    }
    if (assembler_.AddEgoPose(ego.stamp_ns, ego.pose.Planar())) {
      // Accepted though older: the replay started over, and so does the tilt's history.
      if (ego.stamp_ns < last_ego_stamp_ns_) body_tilt_.Reset();
      last_ego_stamp_ns_ = ego.stamp_ns;
      body_tilt_.Add(ego.stamp_ns, ego.pose.rotation);
    } else {
      ++rejected_;
      health_->CountRejected(dds::kEgoStateTopic,
                             "ego state late or repeated (stamp at or before the last one)");
    }
  }
  if (tracks_) {
    while (auto m = tracks_->Take()) {
      TrackedObjects t;
      const dds::Status st = dds::FromMsg(*m, &t);
      if (!st.ok()) {
        health_->CountRejected(dds::kTracksTopic, st.error());
        continue;
      }
      if (t.stamp_ns >= last_tracks_.stamp_ns) last_tracks_ = std::move(t);
    }
  }
  // In exposure order across the cameras, so a set is never closed early by
  // a newer frame of one camera that happened to be taken first.
  std::vector<std::pair<int, msg::CameraImage>> frames;
  for (int c = 0; c < kNumCameras; ++c)
    while (auto m = images_[c]->Take()) frames.emplace_back(c, std::move(*m));
  std::stable_sort(frames.begin(), frames.end(), [](const auto& a, const auto& b) {
    return a.second.header().stamp_ns() < b.second.header().stamp_ns();
  });
  for (auto& [c, m] : frames) {
    const std::string why = AddCameraImage(kCameraChannels[c], m);
    if (!why.empty()) {
      ++rejected_;
      health_->CountRejected(dds::CameraImageTopic(kCameraChannels[c]), why);
    }
  }
}

std::string MapperNode::AddCameraImage(const std::string& channel, msg::CameraImage& m) {
  const std::string id = m.camera_id().c_str();
  const std::string enc = m.encoding().c_str();
  if (id != channel) return "camera_id '" + id + "' on the topic of " + channel;
  const int64_t stamp = m.header().stamp_ns();
  if (stamp < 0 || stamp > dds::kMaxStampNs)
    return "header.stamp_ns: " + std::to_string(stamp) + " is before 1970 or after 2100";
  if (!assembler_.HasRig()) return "";  // nothing can be mapped before the rig: not an error
  const CameraCalibration* cal = assembler_.Calibration(channel);
  if (cal == nullptr) return "channel not in the camera rig";
  std::vector<uint8_t> jpeg;
  cv::Mat raw;
  if (enc == "jpeg") {
    jpeg = std::move(m.data());
    if (jpeg.empty()) return "empty JPEG";
    const std::string why = JpegHeaderMismatch(jpeg, *cal);
    if (!why.empty()) return why;
  } else if (enc == "bgr8") {
    const size_t need = static_cast<size_t>(m.width_px()) * m.height_px() * 3;
    if (m.width_px() == 0 || m.data().size() != need)
      return "bgr8 payload of " + std::to_string(m.data().size()) + " bytes for " +
             std::to_string(m.width_px()) + "x" + std::to_string(m.height_px());
    raw = cv::Mat(static_cast<int>(m.height_px()), static_cast<int>(m.width_px()), CV_8UC3,
                  m.data().data());
  } else {
    return "unsupported encoding '" + enc + "'";
  }
  // Decoded now, as it arrives: when the last camera of a set comes in only
  // its own decode and the mapping are left, which is what keeps latency low.
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  mapping::CameraFrame frame;
  frame.image = mapping::DecodeToWorkingScale(jpeg, raw, cal->width, cal->height,
                                              config_.mapper.bev.decode_reduction, &error);
  if (frame.image.empty()) return channel + ": " + error;
  if (frame.image.data == raw.data) frame.image = frame.image.clone();  // raw aliases the message
  const double decode_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const uint64_t late_before = assembler_.counters().frames_late;
  assembler_.AddImage(channel, stamp, MonoNowNs(), std::move(frame), decode_ms);
  if (assembler_.counters().frames_late > late_before)
    return "frame late or repeated (stamp at or before its camera's last one, or its set is "
           "already mapped)";
  return "";
}

void MapperNode::MapReadySet() {
  if (!assembler_.HasRig()) {
    health_->SetState(dds::HealthState::kDegraded, "waiting for the camera rig");
    return;
  }
  std::optional<AssembledSet> a = assembler_.TakeReady(MonoNowNs());
  if (!a) return;  // no set closed since the last map (or its rate slot was taken)
  a->set.tracked_objects =
      TracksAt(last_tracks_, a->set.stamp_ns, config_.service.tracks_max_age_ms);
  if (a->ego_ok) a->set.body_tilt = body_tilt_.At(a->set.stamp_ns);
  const auto t0 = std::chrono::steady_clock::now();
  VectorMap map;
  mapping::MapReport report;
  const bool ok = mapper_->Map(a->set, &map, &report);
  if (report.body_pitch_rad != 0.0 || report.body_roll_rad != 0.0) ++tilt_undone_;
  for (size_t k = 0; k < report.rejected_reasons.size(); ++k) {
    ++rejected_;
    const std::string& r = report.rejected_reasons[k];
    const std::string channel = r.substr(0, r.find(':'));
    health_->CountRejected(dds::CameraImageTopic(channel), r);
  }
  map.producer = kComponent;
  msg::ProbVectorMap out;
  const dds::Status st = dds::ToMsg(map, ok, &out);
  if (!st.ok()) {
    health_->SetState(dds::HealthState::kError, "map not publishable: " + st.error());
    return;
  }
  if (map_writer_->Write(out)) ++published_;
  // Processing time of the set: its frames' decodes (done as they arrived) and the mapping.
  health_->RecordLatency(std::chrono::steady_clock::now() - t0 +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double, std::milli>(a->decode_ms)));
  const int used = report.cameras_used;
  const int expected = 6;
  if (!ok) {
    health_->SetState(dds::HealthState::kError, "no camera of the set was usable");
  } else if (rig_gate_.pending()) {
    ++degraded_;
    health_->SetState(dds::HealthState::kDegraded, rig_gate_.pending_reason());
  } else if (used < expected || !a->ego_ok) {
    ++degraded_;
    std::ostringstream why;
    why << used << "/" << expected << " cameras";
    for (const auto& m : a->missing) why << ", " << m << " missing or late";
    if (!a->ego_ok) why << ", no ego pose near the set";
    health_->SetState(dds::HealthState::kDegraded, why.str());
  } else {
    health_->SetState(dds::HealthState::kOk);
  }
}

void MapperNode::Run() {
  LOG_INFO(kComponent, "mapping each camera set as it completes, at most "
                           << config_.service.rate_hz << " Hz, on domain "
                           << config_.dds.domain_id);
  sd::Watchdog watchdog;  // systemd WatchdogSec: fed while this loop turns
  while (!stop_ && !dds::ShutdownRequested()) {
    watchdog.Feed();
    // Sleep until an input arrives, or until the open set times out.
    int64_t wait_ns = 50'000'000LL;
    if (const auto deadline = assembler_.OpenSetDeadline())
      wait_ns = std::clamp<int64_t>(*deadline - MonoNowNs(), 1'000'000LL, wait_ns);
    inbox_.WaitFor(std::chrono::nanoseconds(wait_ns));
    Drain();
    MapReadySet();
    LogSynchronisationIfChanged();
  }
}

void MapperNode::LogSynchronisationIfChanged() {
  // Late frames and superseded sets mean inputs arrive out of step or the
  // mapper falls behind; worth a line, at most every 10 s.
  const AssemblerCounters& c = assembler_.counters();
  const int64_t now = MonoNowNs();
  if (c.frames_late == logged_.frames_late && c.sets_superseded == logged_.sets_superseded) return;
  if (now < next_sync_log_ns_) return;
  next_sync_log_ns_ = now + 10'000'000'000LL;
  logged_ = c;
  LOG_WARN(kComponent, "camera sets: " << c.sets_closed << " closed, " << c.sets_skipped_for_rate
                                       << " skipped to hold " << config_.service.rate_hz << " Hz, "
                                       << c.sets_superseded << " superseded (mapper behind), "
                                       << c.frames_late << " frames too late for their set");
}

}  // namespace mapunc::mapper_service
