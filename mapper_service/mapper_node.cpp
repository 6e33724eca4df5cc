#include "mapper_service/mapper_node.hpp"

#include <chrono>
#include <sstream>

#include "common/log.hpp"
#include "common/sd_notify.hpp"
#include "common/time.hpp"
#include "dds/adapters.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::mapper_service {
namespace {

constexpr const char* kComponent = "mapunc-mapper";

}  // namespace

MapperNode::MapperNode(const MapperServiceConfig& config)
    : config_(config),
      assembler_(config.service.max_skew_ms, config.service.max_input_age_ms,
                 config.service.ego_max_age_ms) {
  participant_ = std::make_unique<dds::Participant>(config_.dds, kComponent);
  for (int c = 0; c < 6; ++c)
    // Two queued frames per camera: a slow cycle drops the stale ones.
    images_[c] = participant_->CreateReader<msg::CameraImage>(
        dds::CameraImageTopic(kCameraChannels[c]), &inbox_, 2);
  rig_ = participant_->CreateReader<msg::CameraRig>(dds::kCameraRigTopic, &inbox_, 2);
  ego_ = participant_->CreateReader<msg::EgoState>(dds::kEgoStateTopic, &inbox_, 64);
  map_writer_ = participant_->CreateWriter<msg::ProbVectorMap>(dds::kMapTopic);
  dds::HealthReporterOptions ho;
  ho.period =
      std::chrono::milliseconds(static_cast<int64_t>(config_.service.health_period_s * 1e3));
  health_ = std::make_unique<dds::HealthReporter>(*participant_, kComponent, ho);
  for (const auto& r : images_) health_->AddInput(*r);
  health_->AddInput(*rig_);
  health_->AddInput(*ego_);
  health_->SetOutput(*map_writer_);
  health_->SetState(dds::HealthState::kDegraded, "waiting for the camera rig");
  mapper_ = mapping::CreateMapper(config_.mapper);
}

MapperNode::~MapperNode() = default;

NodeCounters MapperNode::counters() const {
  return {published_.load(), rejected_.load(), degraded_.load()};
}

void MapperNode::Drain() {
  while (auto m = rig_->Take()) {
    std::vector<CameraCalibration> rig;
    const dds::Status st = dds::FromMsg(*m, &rig);
    if (!st.ok()) {
      health_->CountRejected(dds::kCameraRigTopic, st.error());
      continue;
    }
    assembler_.SetRig(rig);
    LOG_INFO(kComponent, "camera rig with " << rig.size() << " cameras");
  }
  while (auto m = ego_->Take()) {
    EgoState ego;
    const dds::Status st = dds::FromMsg(*m, &ego);
    if (!st.ok()) {
      health_->CountRejected(dds::kEgoStateTopic, st.error());
      continue;
    }
    assembler_.AddEgoPose(ego.stamp_ns, ego.pose.Planar());
  }
  for (int c = 0; c < 6; ++c) {
    const std::string channel = kCameraChannels[c];
    while (auto m = images_[c]->Take()) {
      const std::string topic = dds::CameraImageTopic(channel);
      const std::string id = m->camera_id().c_str();
      const std::string enc = m->encoding().c_str();
      std::string why;
      cv::Mat decoded;
      std::vector<uint8_t> jpeg;
      if (id != channel) {
        why = "camera_id '" + id + "' on the topic of " + channel;
      } else if (enc == "jpeg") {
        jpeg = std::move(m->data());
        if (jpeg.empty()) why = "empty JPEG";
      } else if (enc == "bgr8") {
        const size_t need = static_cast<size_t>(m->width_px()) * m->height_px() * 3;
        if (m->width_px() == 0 || m->data().size() != need)
          why = "bgr8 payload of " + std::to_string(m->data().size()) + " bytes for " +
                std::to_string(m->width_px()) + "x" + std::to_string(m->height_px());
        else
          decoded = cv::Mat(static_cast<int>(m->height_px()), static_cast<int>(m->width_px()),
                            CV_8UC3, m->data().data())
                        .clone();
      } else {
        why = "unsupported encoding '" + enc + "'";
      }
      if (why.empty() &&
          !assembler_.AddImage(channel, m->header().stamp_ns(), std::move(jpeg), decoded))
        why = "channel not in the camera rig";
      if (!why.empty()) {
        ++rejected_;
        health_->CountRejected(topic, why);
      }
    }
  }
}

void MapperNode::Tick() {
  if (!assembler_.HasRig()) {
    health_->SetState(dds::HealthState::kDegraded, "waiting for the camera rig");
    return;
  }
  std::optional<AssembledSet> a = assembler_.Assemble();
  if (!a) return;  // no new camera frame since the last map
  const auto t0 = std::chrono::steady_clock::now();
  VectorMap map;
  mapping::MapReport report;
  const bool ok = mapper_->Map(a->set, &map, &report);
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
  health_->RecordLatency(std::chrono::steady_clock::now() - t0);
  const int used = report.cameras_used;
  const int expected = 6;
  if (!ok) {
    health_->SetState(dds::HealthState::kError, "no camera of the set was usable");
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
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / config_.service.rate_hz));
  auto next = Clock::now() + period;
  LOG_INFO(kComponent,
           "mapping at " << config_.service.rate_hz << " Hz on domain " << config_.dds.domain_id);
  sd::Watchdog watchdog;  // systemd WatchdogSec: fed while this loop turns
  while (!stop_ && !dds::ShutdownRequested()) {
    watchdog.Feed();
    const auto now = Clock::now();
    if (now < next) {
      const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next - now);
      inbox_.WaitFor(std::max(std::chrono::milliseconds(1), wait));
      Drain();
      continue;
    }
    Drain();
    Tick();
    next += period;
    if (Clock::now() > next) next = Clock::now() + period;  // behind: skip, never pile up
  }
}

}  // namespace mapunc::mapper_service
