// The live part of `mapunc run`: starts mapunc-predictor and mapunc-mapper as
// processes on the run's domain, waits until the recorder sees both, starts
// mapunc-bridge to play the drive, records while it plays (progress every
// 2 s), drains the pipeline when the drive ends and stops every process
// (SIGTERM, then SIGKILL after o.stop_timeout_s). Ctrl-C stops at once; a
// service that ends by itself fails the run.
#pragma once

#include <string>

#include "run/run_options.hpp"
#include "run/supervision_outcome.hpp"

namespace mapunc::run {

/// Runs the services over the drive, recording into `bag_path`; logs in o.out/logs.
/// Never throws for a service's failure: the outcome says what happened.
SupervisionOutcome SuperviseServices(const RunOptions& o, const std::string& bag_path);

}  // namespace mapunc::run
