// Command-line options `mapunc run` and `mapunc soak` share: the drive, the
// results directory, the rate, the domain, configs, executables and timeouts.
#pragma once

#include <string>

#include "common/args.hpp"
#include "run/run_options.hpp"

namespace mapunc::tools {

/// The UTC time as 20261223-203000, for default result directories.
std::string UtcStamp();

/// --drive (required), --version, --out (default `default_out`), --rate
/// (default 1, >= 0), --domain-id (default private, from the process id),
/// --config-dir, --bin-dir, --startup-timeout-s (60), --stop-timeout-s (10).
/// Throws ArgError for a bad value.
run::RunOptions ParseRunBasics(const Args& args, const std::string& default_out);

/// The flags ParseRunBasics reads, for Args.
const std::vector<std::string>& RunBasicFlags();

}  // namespace mapunc::tools
