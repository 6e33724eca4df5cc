// A run's recording read back for the summary: per topic, when each sample
// arrived and from which writer (the rates); the inputs each map and
// prediction names (the end-to-end latency and the ablation); the services'
// health reports. Reads a bag; opens no DDS participant.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "recording/bag.hpp"
#include "run/run_stats.hpp"
#include "run/supervision_outcome.hpp"

namespace mapunc::run {

/// The inputs one live prediction names (header.input_stamps_ns = [map, tracks]).
struct PredictionInputs {
  int64_t stamp_ns = 0;
  int64_t map_stamp_ns = 0;  // 0: made without a map
  int64_t tracks_stamp_ns = 0;
};

struct RecordedTraffic {
  std::map<std::string, std::vector<Arrival>> arrivals;  // per topic, cameras included
  LatencyInputs latency;
  std::vector<PredictionInputs> predictions;                               // in receive order
  std::map<std::string, std::vector<HealthLatencyReport>> health_latency;  // per service
  std::map<std::string, std::map<std::string, int64_t>> health_states;     // service -> state -> n
  std::map<std::string, std::string> health_last_error;                    // per service
  std::map<std::string, int64_t> undecodable;                              // per topic
};

/// Reads the map, predictions, tracks, ego state and health topics of `bag`
/// and adds the camera arrivals the run's monitor saw (images are not recorded).
RecordedTraffic ReadRecordedTraffic(const BagReader& bag,
                                    const std::vector<CameraArrival>& cameras);

}  // namespace mapunc::run
