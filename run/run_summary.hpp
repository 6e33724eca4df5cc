// The measured part of RUN_DIR/summary.json (docs/pipeline.md lists every
// key): what was run, how each process ended, per-topic rates, end-to-end and
// per-service latency, health states, the bridge's own summary. Built from
// plain data, so it is tested without processes; the scores are added by
// run_scoring.hpp.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "run/recording_readback.hpp"
#include "run/run_options.hpp"
#include "run/run_stats.hpp"
#include "run/supervision_outcome.hpp"

namespace mapunc::run {

/// What the summary is built from besides the options.
struct SummaryInputs {
  std::string recording;  // the bag's path
  const SupervisionOutcome* live = nullptr;
  const RecordedTraffic* recorded = nullptr;
  std::map<std::string, double> camera_rates;  // per camera topic: the drive's recorded rate
  nlohmann::json bridge_summary;               // RUN_DIR/bridge_summary.json (null if absent)
};

/// Rates: the services' topics at their registered rate, cameras at the
/// drive's recorded rate, scaled by --rate (0 for --rate 0 and --lockstep).
/// Latency: end to end from the recording; per service from its health
/// reports (SummarizeHealthLatency).
nlohmann::json BuildRunSummary(const RunOptions& o, const SummaryInputs& in);

/// {p50, p99, mean, max, count}; a NaN figure (no values) becomes null.
nlohmann::json DistributionJson(const Distribution& d);

}  // namespace mapunc::run
