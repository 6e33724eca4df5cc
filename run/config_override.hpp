// A service config as the run uses it: configs/<svc>.yaml with one value
// changed, written into the run directory (the shipped file stays as it is),
// with a first line that says what changed.
#pragma once

#include <string>

#include "run/run_options.hpp"

namespace mapunc::run {

/// Writes `config_dir`/<svc>.yaml with <section>.<key> set to `value` as
/// `out_dir`/<svc>.yaml and returns that path. Throws (yaml-cpp) when the
/// shipped file cannot be read.
std::string WriteConfigOverride(const std::string& config_dir, const std::string& out_dir,
                                const std::string& svc, const std::string& section,
                                const std::string& key, double value);

/// How long the bridge of a run waits for its subscribers, and then for the
/// run's start signal (bridge/start_signal.hpp).
constexpr double kRunBridgeWaitS = 10.0;

/// The bridge's config for a run: it waits (up to kRunBridgeWaitS) until every
/// camera topic has a reader before it publishes, so the first images and
/// tracks are not sent before discovery has matched the mapper and the
/// predictor (a vehicle's sensor stand-in does not wait: the shipped config says 0).
std::string WriteRunBridgeConfig(const RunOptions& o);

/// The predictor's config in lockstep: the bridge holds the next cycle until
/// the prediction of this one is out, so no newer map can come; a tracks
/// message must not wait for one (map_wait_ms 0).
std::string WriteLockstepPredictorConfig(const RunOptions& o);

}  // namespace mapunc::run
