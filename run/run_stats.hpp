// Statistics of a pipeline run, from what was recorded: per-topic achieved
// rate with lost and late counts, and the end-to-end latency from a camera
// image to the prediction that used it. Plain data in, figures out.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace mapunc::run {

/// p-quantile (p in [0, 1]) with linear interpolation; NaN when empty.
double Quantile(std::vector<double> values, double p);

struct Distribution {
  int64_t count = 0;
  double p50 = 0.0, p99 = 0.0, mean = 0.0, max = 0.0;  // NaN when count == 0
};
Distribution Summarize(const std::vector<double>& values);

/// One received sample of a topic: when it arrived (wall ns), which writer
/// sent it and its per-writer sequence number (header.seq, 1, 2, ...).
struct Arrival {
  int64_t receive_ns = 0;
  std::string producer;
  uint32_t seq = 0;
};

struct RateStats {
  double nominal_hz = 0.0;
  double achieved_hz = 0.0;  // per producer, averaged: (n - 1) / (last - first)
  int64_t messages = 0;
  int64_t producers = 0;
  int64_t lost = 0;         // sequence numbers never received (gaps), all producers
  int64_t late = 0;         // arrivals more than 1.5 nominal periods after the previous one
  double duration_s = 0.0;  // first to last arrival (longest producer)
};

/// Rates of one topic. Each producer is measured on its own (several services
/// publish health), then averaged, so achieved_hz compares to the per-writer
/// nominal rate.
RateStats ComputeRate(std::vector<Arrival> arrivals, double nominal_hz);

/// The data the end-to-end latency needs, all wall-clock ns on one machine.
struct LatencyInputs {
  /// Camera image stamp -> when the bridge published it (header.publish_time_ns).
  std::unordered_map<int64_t, int64_t> camera_publish_ns;
  /// Map stamp -> the camera image stamps it was made from.
  std::unordered_map<int64_t, std::vector<int64_t>> map_inputs;
  /// Map stamp -> when the mapper published it (optional: splits the latency).
  std::unordered_map<int64_t, int64_t> map_publish_ns;
  struct Prediction {
    int64_t receive_ns = 0;    // when the prediction arrived at the recorder
    int64_t map_stamp_ns = 0;  // the map it used (0: none)
  };
  std::vector<Prediction> predictions;
};

struct LatencyResult {
  std::vector<double> end_to_end_ms;  // one per prediction that traces back to a camera image
  // The same split at the map's publish time (when known): oldest camera
  // image -> map published, and map published -> prediction received.
  std::vector<double> camera_to_map_ms, map_to_prediction_ms;
  // Spread of the camera images one map used: newest - oldest publish time.
  std::vector<double> camera_spread_ms;
  int64_t without_map = 0;  // predictions made without a map (kinematic fallback)
  int64_t untraced = 0;     // map or camera publish time not found
};

/// For each prediction: its receive time minus the publish time of the oldest
/// camera image of the map it used.
LatencyResult EndToEndLatency(const LatencyInputs& in);

/// One health report's processing-time figures: its window's percentiles and
/// how many cycles the service had run by then (outputs_published).
struct HealthLatencyReport {
  uint64_t cycles = 0;
  double p50_ms = 0.0, p99_ms = 0.0;
};

struct HealthLatencySummary {
  double p50_ms = 0.0;  // median of the reported p50s (NaN without reports)
  double p99_ms = 0.0;  // 99th percentile of the reported p99s, once windows are full enough
  size_t messages = 0;
  // The largest p99 reported while the service had run fewer than
  // min_cycles_for_p99 cycles; NaN when there was no such report.
  double startup_p99_ms = 0.0;
  // No report reached min_cycles_for_p99 (a short run): p99_ms then comes
  // from the start-up reports.
  bool p99_from_startup_only = false;
};

/// A window of fewer than a hundred cycles has no 99th percentile: its "p99"
/// is its slowest cycle, and a service's first cycles are slow once (lookup
/// tables, first DDS writes). Those reports give startup_p99_ms, the rest p99_ms.
HealthLatencySummary SummarizeHealthLatency(const std::vector<HealthLatencyReport>& reports,
                                            uint64_t min_cycles_for_p99 = 100);

}  // namespace mapunc::run
