// The scoring steps of a run as `mapunc eval ...` subcommands (this very
// executable, o.self) running in the background, so the evaluations overlap
// each other and the ablation replay; Finish() waits for one.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run/child_process.hpp"
#include "run/run_options.hpp"

namespace mapunc::run {

/// `mapunc <args...>` as a child process with its output in `log`.
class BackgroundSubcommand {
 public:
  /// A subcommand that cannot be started is reported on stderr; Finish() then fails.
  BackgroundSubcommand(const RunOptions& o, const std::string& what, std::vector<std::string> args,
                       const std::string& log);
  /// Waits (up to an hour); true when it exited 0, else reported on stderr.
  bool Finish();
  /// After a failed Finish(): why, as the subcommand said it (its log's last error line), or
  /// where to look.
  const std::string& failure() const { return failure_; }

 private:
  std::string what_, log_, failure_;
  std::unique_ptr<ChildProcess> process_;
};

/// `mapunc eval map` of the maps in `bag` into EvalMapJsonPath(o).
std::unique_ptr<BackgroundSubcommand> StartEvalMap(const RunOptions& o, const std::string& bag);
std::string EvalMapJsonPath(const RunOptions& o);

/// `mapunc eval prediction` of the predictions in `bag` into
/// o.out/eval_prediction_<tag>.json.
std::unique_ptr<BackgroundSubcommand> StartEvalPrediction(const RunOptions& o,
                                                          const std::string& bag,
                                                          const std::string& tag);
/// Its JSON once it succeeded, else null.
nlohmann::json FinishEvalPrediction(const RunOptions& o, BackgroundSubcommand& eval,
                                    const std::string& tag);

}  // namespace mapunc::run
