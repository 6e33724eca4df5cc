// Starting the three services as processes, shared by `mapunc run` (one pass
// of the drive) and `mapunc soak` (the drive looped, services killed and
// restarted): the command lines, the bridge's replay flags, one start with
// its log, and the wait until mapper and predictor are up.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dds/dds_options.hpp"
#include "run/child_process.hpp"
#include "run/run_options.hpp"

namespace mapunc::run {

/// The DDS settings of the run's own participant (recorder, soak observer):
/// the run's domain, the loopback profile, the observer identity when secured.
dds::DdsOptions RunParticipantOptions(const RunOptions& o);

/// The command line of service `svc` ("bridge", "mapper", "predictor"): its
/// executable in o.bin_dir, its config (the bridge's and, in lockstep, the
/// predictor's rewritten into o.out, see config_override.hpp) and the domain.
std::vector<std::string> ServiceArgv(const RunOptions& o, const std::string& svc);

/// The bridge's replay flags: the drive, its version, the summary file, the
/// rate (or lockstep) and the scenes.
std::vector<std::string> BridgeReplayArgs(const RunOptions& o);

/// Starts mapunc-`svc` with ServiceArgv + `extra`, its output appended to
/// o.out/logs/<svc>.log; says so on stderr, prefixed with `who`.
std::unique_ptr<ChildProcess> StartService(const RunOptions& o, const std::string& svc,
                                           const std::vector<std::string>& extra,
                                           const std::string& who);

/// What watches the services' topics while they come up (the run's recorder,
/// the soak's observer).
class TopicWatch {
 public:
  virtual ~TopicWatch() = default;
  virtual void Poll(std::chrono::milliseconds timeout) = 0;
  virtual uint64_t Matched(const std::string& topic) const = 0;  // writers matched now
};

/// Returns once the watch matches the map and predictions writers (and has
/// let discovery settle); throws std::runtime_error when one of `services`
/// ends or o.startup_timeout_s passes after `t0_mono_ns`. Returns early on Ctrl-C.
void WaitUntilMapperAndPredictorAreUp(const RunOptions& o, int64_t t0_mono_ns, TopicWatch& watch,
                                      const std::vector<ChildProcess*>& services);

}  // namespace mapunc::run
