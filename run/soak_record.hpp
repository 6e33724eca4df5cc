// What a soak saw, as plain data (no DDS): every sample of every topic (its
// arrival, the samples missing before it, whether it came late), the
// end-to-end latency, health and predictions, a 1 s sample of each service
// process, and when each fault really began and ended. The report
// (soak_report.hpp) computes every figure from this, so it is tested without
// processes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mapunc::run {

struct TopicEvent {
  double t_s = 0;     // arrival, seconds since the soak began
  uint32_t lost = 0;  // samples of the same writer missing just before this one
  bool late = false;  // arrived more than kLateMs after it was written
};

struct TopicSeries {
  bool reliable = false;  // the observer's reader is reliable: a gap is a loss
  std::vector<TopicEvent> events;
};

struct ProcessSample {
  double t_s = 0;
  int incarnation = 0;  // 0 for the first process, +1 per restart
  double rss_mb = 0, cpu_pct = 0;
  int threads = 0, open_files = 0;
};

enum class HealthLevel { kOk, kDegraded, kError };

struct HealthEvent {
  double t_s = 0;
  std::string service;
  HealthLevel level = HealthLevel::kOk;
};

struct PredictionEvent {
  double t_s = 0;
  bool map_used = false;
};

struct LatencySample {
  double t_s = 0, ms = 0;  // tracks written -> predictions received
};

struct FaultRecord {
  std::string kind, target;
  std::optional<double> at_s, ends_s;  // as carried out (unset: not reached)
};

struct SoakRecord {
  double duration_s = 0;  // from the bridge's first start to the end (or Ctrl-C)
  std::map<std::string, TopicSeries> topics;
  std::map<std::string, std::vector<ProcessSample>> processes;  // by service
  std::vector<LatencySample> latency;
  std::vector<HealthEvent> health;
  std::vector<PredictionEvent> predictions;
  std::vector<FaultRecord> faults;
  std::map<std::string, int> restarts;  // by service: after a kill or a crash
  int crashes = 0;                      // services that ended without being told to
  /// Maps and predictions received that break the contract (dds/adapters.hpp), by topic.
  std::map<std::string, uint64_t> violations;
};

/// A sample arriving later than this after its publish time counts as late.
constexpr double kLateMs = 100.0;

}  // namespace mapunc::run
