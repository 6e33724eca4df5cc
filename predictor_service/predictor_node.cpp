#include "predictor_service/predictor_node.hpp"

#include <algorithm>
#include <chrono>

#include "common/log.hpp"
#include "common/sd_notify.hpp"
#include "common/time.hpp"
#include "dds/adapters.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"
#include "predictor_service/agent_bound.hpp"
#include "predictor_service/tracks_gate.hpp"

namespace mapunc::predictor_service {
namespace {
constexpr const char* kComponent = "mapunc-predictor";
}  // namespace

PredictorNode::PredictorNode(const PredictorServiceConfig& config)
    : config_(config), engine_(config.predictor, config.engine) {
  participant_ = std::make_unique<dds::Participant>(config_.dds, kComponent);
  map_reader_ = participant_->CreateReader<msg::ProbVectorMap>(dds::kMapTopic, &inbox_, 2);
  tracks_reader_ = participant_->CreateReader<msg::TrackedObjects>(dds::kTracksTopic, &inbox_, 8);
  ego_reader_ = participant_->CreateReader<msg::EgoState>(dds::kEgoStateTopic, &inbox_, 64);
  writer_ = participant_->CreateWriter<msg::PredictedTrajectories>(dds::kPredictionsTopic);
  dds::HealthReporterOptions ho;
  ho.period =
      std::chrono::milliseconds(static_cast<int64_t>(config_.service.health_period_s * 1e3));
  health_ = std::make_unique<dds::HealthReporter>(*participant_, kComponent, ho);
  health_->AddInput(*map_reader_);
  health_->AddInput(*tracks_reader_);
  health_->AddInput(*ego_reader_);
  health_->SetOutput(*writer_);
  health_->SetState(dds::HealthState::kDegraded, "waiting for a map");
}

PredictorNode::~PredictorNode() = default;

NodeCounters PredictorNode::counters() const {
  return {published_.load(), rejected_.load(), fallback_.load()};
}

void PredictorNode::DrainEgo() {
  while (auto m = ego_reader_->Take()) {
    EgoState ego;
    const dds::Status st = dds::FromMsg(*m, &ego);
    if (!st.ok()) {
      ++rejected_;
      health_->CountRejected(dds::kEgoStateTopic, st.error());
      continue;
    }
    std::string why;
    if (!engine_.OnEgo(ego, &why)) {
      ++rejected_;
      health_->CountRejected(dds::kEgoStateTopic, why);
    }
  }
}

bool PredictorNode::DrainMaps() {
  bool any = false;
  while (auto m = map_reader_->Take()) {
    VectorMap map;
    bool valid = false;
    const dds::Status st = dds::FromMsg(*m, &map, &valid);
    if (!st.ok()) {
      ++rejected_;
      health_->CountRejected(dds::kMapTopic, st.error());
      continue;
    }
    engine_.OnMap(map, valid);
    any = true;
  }
  return any;
}

void PredictorNode::HandleTracks(const msg::TrackedObjects& m) {
  const auto t0 = std::chrono::steady_clock::now();
  TrackedObjects tracks;
  const dds::Status st = dds::FromMsg(m, &tracks);
  if (!st.ok()) {
    ++rejected_;
    health_->CountRejected(dds::kTracksTopic, st.error());
    return;
  }
  const uint64_t nan_before = engine_.history_counters().rejected_non_finite;
  prediction::EngineOutput out = engine_.OnTracks(tracks);
  if (engine_.history_counters().rejected_non_finite > nan_before)
    health_->CountRejected(dds::kTracksTopic, "agent with a non-finite field skipped");
  if (out.dropped) {
    ++rejected_;
    health_->CountRejected(dds::kTracksTopic, out.reason);
    return;
  }
  const size_t over = KeepWithinAgentBound(&out.set);
  if (over > 0) {
    out.degraded = true;
    out.reason += std::string(out.reason.empty() ? "" : "; ") + std::to_string(over) +
                  " agents beyond the contract's " + std::to_string(dds::kMaxAgents) +
                  " not predicted (the farthest from the ego)";
  }
  msg::PredictedTrajectories msg_out;
  const dds::Status ws = dds::ToMsg(out.set, out.map_uncertainty_used, &msg_out);
  if (!ws.ok()) {
    health_->SetState(dds::HealthState::kError, "predictions not publishable: " + ws.error());
    return;
  }
  msg_out.header().producer(kComponent);
  writer_->Write(msg_out);
  ++published_;
  if (out.degraded) {
    if (!out.map_used) ++fallback_;
    health_->SetState(dds::HealthState::kDegraded,
                      out.map_used ? out.reason : "kinematic fallback: " + out.reason);
  } else {
    health_->SetState(dds::HealthState::kOk);
  }
  health_->RecordLatency(std::chrono::steady_clock::now() - t0);
}

void PredictorNode::Run() {
  const int64_t map_wait_ns = static_cast<int64_t>(config_.service.map_wait_ms * 1e6);
  LOG_INFO(kComponent, "predicting every tracks message with the next map (waiting at most "
                           << config_.service.map_wait_ms << " ms), domain "
                           << config_.dds.domain_id << ", map uncertainty "
                           << (config_.predictor.use_map_uncertainty ? "on" : "off"));
  TracksGate<msg::TrackedObjects> gate(map_wait_ns, /*max_held=*/3);
  sd::Watchdog watchdog;  // systemd WatchdogSec: fed while this loop turns
  while (!stop_ && !dds::ShutdownRequested()) {
    watchdog.Feed();
    int64_t wait_ns = 50'000'000LL;
    if (const auto due = gate.Deadline())
      wait_ns = std::clamp<int64_t>(*due - MonoNowNs(), 0, wait_ns);
    if (wait_ns > 0) inbox_.WaitFor(std::chrono::nanoseconds(wait_ns));
    DrainEgo();
    while (auto m = tracks_reader_->Take())
      if (auto superseded = gate.OnTracks(std::move(*m), MonoNowNs())) HandleTracks(*superseded);
    const bool new_map = DrainMaps();
    for (const auto& due : gate.Release(new_map, MonoNowNs())) HandleTracks(due);
  }
  for (const auto& held : gate.Flush()) HandleTracks(held);  // nothing received is left unanswered
}

}  // namespace mapunc::predictor_service
