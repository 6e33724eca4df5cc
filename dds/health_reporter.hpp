// Per-service health on mapunc/health: once per period (1 s) a ServiceHealth
// with the service's state, the measured rate and QoS counters of each input,
// output counters, cycle-latency percentiles and the last error; and a
// one-line status in the log every few seconds.
//
// It runs on its own thread so health keeps flowing while the service thread
// is busy; the service feeds it through the thread-safe calls below. The
// reported state is the worse of the state the service set and what the
// reporter sees itself: an input with a nominal rate that delivered nothing
// during the last period, or a main output published at less than half its
// nominal rate, makes the service DEGRADED. last_error is cleared once no
// error has been reported for `error_hold` while the service says OK.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dds/msg_types.hpp"
#include "dds/participant.hpp"

namespace mapunc::dds {

enum class HealthState { kOk, kDegraded, kError };
const char* HealthStateName(HealthState s);

struct HealthReporterOptions {
  std::chrono::milliseconds period{1000};       // publishing period
  std::chrono::milliseconds log_every{5000};    // one status line this often (0: never)
  size_t latency_window = 512;                  // cycles the percentiles are taken over
  std::chrono::milliseconds error_hold{10000};  // an error stays in last_error this long
};

class HealthReporter {
 public:
  /// Creates the health writer on `participant` and starts publishing.
  /// Throws DdsError (e.g. service name longer than 32 characters).
  HealthReporter(Participant& participant, const std::string& service,
                 HealthReporterOptions options = {});
  ~HealthReporter();
  HealthReporter(const HealthReporter&) = delete;
  HealthReporter& operator=(const HealthReporter&) = delete;

  /// Reports an input. `stats` is called from the reporter thread; it must
  /// stay valid for the reporter's lifetime. nominal_rate_hz 0: not periodic.
  void AddInput(const std::string& topic, double nominal_rate_hz,
                std::function<EndpointStats()> stats);
  template <class T>
  void AddInput(const Reader<T>& reader) {
    AddInput(reader.topic().name, reader.topic().nominal_rate_hz,
             [&reader] { return reader.Stats(); });
  }
  /// Reports the service's main output (published count, offered deadline
  /// misses). nominal_rate_hz > 0: publishing at less than half of it is DEGRADED.
  void SetOutput(std::function<EndpointStats()> stats, double nominal_rate_hz = 0.0);
  template <class T>
  void SetOutput(const Writer<T>& writer) {
    SetOutput([&writer] { return writer.Stats(); }, writer.topic().nominal_rate_hz);
  }

  /// A sample from `topic` was malformed or unusable and skipped; `why` becomes
  /// last_error and is counted under its key (RejectionReason) in rejected_by_reason.
  void CountRejected(const std::string& topic, const std::string& why);
  /// Processing time of one cycle.
  void RecordLatency(std::chrono::nanoseconds cycle_time);
  /// The service's own view; `reason` (when not empty) becomes last_error.
  void SetState(HealthState state, const std::string& reason = "");
  void SetLastError(const std::string& error);

  /// The report as it would be published now (also advances the rate windows).
  msg::ServiceHealth BuildReport();
  /// Health writer counters (for tests and the service's own log).
  EndpointStats WriterStats() const;

 private:
  struct Input {
    std::string topic;
    double nominal_rate_hz = 0.0;
    std::function<EndpointStats()> stats;
    uint64_t last_received = 0;
    int64_t last_mono_ns = 0;
    uint64_t rejected = 0;
    std::map<std::string, uint64_t> rejected_by_reason;
  };
  void NoteError(const std::string& error);  // with mu_ held
  void Run();
  void LogLine(const msg::ServiceHealth& h);

  std::string service_;
  HealthReporterOptions options_;
  std::unique_ptr<Writer<msg::ServiceHealth>> writer_;

  mutable std::mutex mu_;
  std::vector<Input> inputs_;
  std::function<EndpointStats()> output_;
  double output_nominal_hz_ = 0.0;
  uint64_t output_last_published_ = 0;
  int64_t output_last_mono_ns_ = 0;
  std::vector<double> latencies_ms_;  // ring buffer
  size_t latency_next_ = 0;
  HealthState state_ = HealthState::kOk;
  std::string last_error_;
  int64_t last_error_mono_ns_ = 0;

  std::mutex run_mu_;
  std::condition_variable run_cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace mapunc::dds
