// mapunc-predictor's DDS side: readers for mapunc/map, mapunc/tracks and
// mapunc/ego_state; a writer for mapunc/predictions; health at 1 Hz. The loop
// runs on the caller's thread: maps and ego states are taken as they come
// (newest wins); each tracks message is predicted once, as soon as the next
// map arrives (or after service.map_wait_ms) — one output per tracks message
// (10 Hz), stamped [map stamp, tracks stamp].
#pragma once

#include <atomic>
#include <memory>

#include "dds/health_reporter.hpp"
#include "dds/participant.hpp"
#include "prediction/prediction_engine.hpp"
#include "predictor_service/service_options.hpp"

namespace mapunc::predictor_service {

struct NodeCounters {
  uint64_t published = 0;
  uint64_t rejected = 0;  // malformed messages on any input
  uint64_t fallback = 0;  // published without a usable map
};

class PredictorNode {
 public:
  /// Creates the participant, readers, writer and health reporter (throws at startup).
  explicit PredictorNode(const PredictorServiceConfig& config);
  ~PredictorNode();

  /// Runs until Stop() or the process is asked to shut down.
  void Run();
  void Stop() { stop_ = true; }
  NodeCounters counters() const;

 private:
  void DrainEgo();
  bool DrainMaps();  // true when a map was taken
  void HandleTracks(const msg::TrackedObjects& m);

  PredictorServiceConfig config_;
  std::unique_ptr<dds::Participant> participant_;
  dds::Inbox inbox_;
  std::unique_ptr<dds::Reader<msg::ProbVectorMap>> map_reader_;
  std::unique_ptr<dds::Reader<msg::TrackedObjects>> tracks_reader_;
  std::unique_ptr<dds::Reader<msg::EgoState>> ego_reader_;
  std::unique_ptr<dds::Writer<msg::PredictedTrajectories>> writer_;
  std::unique_ptr<dds::HealthReporter> health_;
  prediction::PredictionEngine engine_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> published_{0}, rejected_{0}, fallback_{0};
};

}  // namespace mapunc::predictor_service
