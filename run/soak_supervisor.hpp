// The live part of `mapunc soak`: mapper and predictor started as processes
// (as `mapunc run` starts them), then the bridge looping the drive without
// end; the observer records every topic; each process is sampled from /proc
// every second; the fault plan is carried out at its times (kill and
// restart as systemd would, SIGSTOP/SIGCONT, bridge restarts, faults the
// bridge plays through its control file); a service that ends by itself is
// a crash, restarted at once. Ends after the duration or on Ctrl-C, stopping
// every process, SIGCONT first for a stopped one.
#pragma once

#include <functional>
#include <string>

#include "run/soak_options.hpp"
#include "run/soak_plan.hpp"
#include "run/soak_record.hpp"

namespace mapunc::run {

/// Runs the soak; what it saw goes to *record (also when interrupted or a
/// service did not come up: then *error says why and the record is short).
/// Returns false on such a failure.
/// `checkpoint` is called with the record so far once a minute: a soak that
/// dies (see docs/robustness.md, "What the soak found") leaves its figures.
bool SuperviseSoak(const SoakOptions& o, const FaultPlan& plan, SoakRecord* record,
                   std::string* error, const std::function<void(const SoakRecord&)>& checkpoint);

}  // namespace mapunc::run
