// The recorder inside `mapunc run`: one DDS participant on the run's domain
// (loopback profile) that stores the map, predictions, health, tracks and ego
// state into the run's bag and, the same bytes, into an MCAP file beside it
// (RUN_DIR/recording.mcap, for Foxglove and other MCAP tools), and watches
// the cameras (stamps, publish times, arrivals; no images) and the services'
// health while the drive plays.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dds/bag_io.hpp"
#include "dds/participant.hpp"
#include "recording/bag.hpp"
#include "run/run_options.hpp"
#include "run/service_launch.hpp"
#include "run/supervision_outcome.hpp"

namespace mapunc::run {

/// The last health report of one service, for the progress line.
struct LatestHealth {
  std::string state = "-";
  float p50_ms = 0, p99_ms = 0;
  uint64_t outputs = 0;
  std::string last_error;
};

class LiveRecorder : public TopicWatch {
 public:
  /// Creates the participant (domain o.domain_id, configs/dds/localhost.xml)
  /// and its readers; the bag is created at `bag_path`, the MCAP file beside
  /// it (dds::McapPathBeside).
  LiveRecorder(const RunOptions& o, const std::string& bag_path);

  /// Stores what arrived, waiting up to `timeout` for the recorded topics.
  void Poll(std::chrono::milliseconds timeout) override;

  uint64_t Written(const std::string& topic) const;           // stored in the bag so far
  uint64_t Matched(const std::string& topic) const override;  // writers matched now
  /// Writers matched now on each topic the bridge publishes (cameras, ego
  /// state, tracks), in a fixed order: compared before and after a bridge
  /// starts, they tell when the recorder sees that bridge.
  std::vector<uint64_t> BridgeTopicsMatched() const;
  const std::map<std::string, LatestHealth>& health() const { return health_by_service_; }
  const std::vector<CameraArrival>& cameras() const { return camera_arrivals_; }
  /// Per recorded and camera topic: what the readers dropped or lost so far.
  std::map<std::string, uint64_t> Dropped() const;
  /// Stores what is still queued, flushes the bag and completes the MCAP file.
  void Finish();

 private:
  BagWriter bag_;
  dds::McapRecording mcap_;
  dds::Participant participant_;
  int64_t mono_to_wall_;
  std::unique_ptr<dds::BagRecorder> recorder_;
  std::vector<std::unique_ptr<dds::Reader<msg::CameraImage>>> cameras_;
  std::unique_ptr<dds::Reader<msg::ServiceHealth>> health_;
  std::vector<CameraArrival> camera_arrivals_;
  std::map<std::string, LatestHealth> health_by_service_;
};

}  // namespace mapunc::run
