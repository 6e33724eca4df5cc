// The settings of one `mapunc soak`, as tools/cmd_soak.cpp parses them.
#pragma once

#include <string>

#include "run/run_options.hpp"

namespace mapunc::run {

struct SoakOptions {
  RunOptions run;           // drive, OUT, rate, domain, configs, executables, timeouts
  double duration_s{};      // from the bridge's first start
  std::string plan_path{};  // the fault plan (the shipped default when --faults is absent)
  double progress_period_s{};
};

}  // namespace mapunc::run
