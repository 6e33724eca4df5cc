// The soak's observer: one DDS participant on the soak's domain (loopback
// profile) reading every topic. Each sample becomes a TopicEvent of the
// record (arrival, sequence gap per writer, lateness); predictions also give
// map_used and the end-to-end latency (tracks written -> predictions
// received, matched by the tracks stamp); health gives each service's state;
// maps and predictions are checked against the contract (dds/adapters.hpp)
// and violations counted. Nothing is stored but these figures: an hour of
// maps and predictions would be gigabytes.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>

#include "dds/participant.hpp"
#include "run/run_options.hpp"
#include "run/service_launch.hpp"
#include "run/soak_record.hpp"
#include "run/soak_stats.hpp"

namespace mapunc::run {

class SoakObserver : public TopicWatch {
 public:
  SoakObserver(const RunOptions& o, SoakRecord* record);
  ~SoakObserver() override;

  /// Times are seconds since `t0_mono_ns`; samples before Begin are not recorded.
  void Begin(int64_t t0_mono_ns);
  void Poll(std::chrono::milliseconds timeout) override;
  uint64_t Matched(const std::string& topic) const override;

  /// Maps and predictions that broke the contract, by topic.
  const std::map<std::string, uint64_t>& violations() const { return violations_; }
  /// The last state each service reported ("OK", "DEGRADED", "ERROR").
  const std::map<std::string, std::string>& health() const { return health_state_; }

 private:
  struct Channels;  // the typed readers (soak_observer.cpp)
  template <class Reader, class OnSample>
  void Drain(Reader& reader, const std::string& topic, OnSample&& on_sample);

  SoakRecord* record_;
  dds::Participant participant_;
  dds::Inbox inbox_;
  std::unique_ptr<Channels> ch_;
  int64_t t0_mono_ns_ = -1;
  int64_t mono_to_wall_ns_;
  std::map<std::string, SeqTracker> seq_;
  std::map<int64_t, int64_t> tracks_published_;  // tracks stamp -> publish time (wall ns)
  std::deque<int64_t> tracks_order_;             // its stamps by arrival
  std::map<std::string, uint64_t> violations_;
  std::map<std::string, std::string> health_state_;
};

}  // namespace mapunc::run
