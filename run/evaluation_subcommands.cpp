#include "run/evaluation_subcommands.hpp"

#include <chrono>
#include <cstdio>
#include <exception>

#include "run/json_file.hpp"

namespace mapunc::run {

BackgroundSubcommand::BackgroundSubcommand(const RunOptions& o, const std::string& what,
                                           std::vector<std::string> args, const std::string& log)
    : what_(what), log_(log) {
  args.insert(args.begin(), o.self);
  try {
    process_ = std::make_unique<ChildProcess>(what, args, log);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapunc run: %s\n", e.what());
  }
}

bool BackgroundSubcommand::Finish() {
  if (!process_) return false;
  const auto s = process_->WaitFor(std::chrono::hours(1));
  if (s && s->Success()) return true;
  std::fprintf(stderr, "mapunc run: `mapunc %s` failed (%s); see %s\n", what_.c_str(),
               s ? s->Describe().c_str() : "timeout", log_.c_str());
  return false;
}

std::unique_ptr<BackgroundSubcommand> StartEvalMap(const RunOptions& o, const std::string& bag) {
  return std::make_unique<BackgroundSubcommand>(
      o, "eval map",
      std::vector<std::string>{"eval", "map", "--drive", o.drive, "--version", o.version, "--maps",
                               bag, "--json", EvalMapJsonPath(o)},
      o.out + "/logs/eval_map.log");
}

std::string EvalMapJsonPath(const RunOptions& o) { return o.out + "/eval_map.json"; }

std::unique_ptr<BackgroundSubcommand> StartEvalPrediction(const RunOptions& o,
                                                          const std::string& bag,
                                                          const std::string& tag) {
  return std::make_unique<BackgroundSubcommand>(
      o, "eval prediction",
      std::vector<std::string>{"eval", "prediction", "--drive", o.drive, "--version", o.version,
                               "--predictions", bag, "--json",
                               o.out + "/eval_prediction_" + tag + ".json"},
      o.out + "/logs/eval_prediction_" + tag + ".log");
}

nlohmann::json FinishEvalPrediction(const RunOptions& o, BackgroundSubcommand& eval,
                                    const std::string& tag) {
  return eval.Finish() ? LoadJsonOrNull(o.out + "/eval_prediction_" + tag + ".json")
                       : nlohmann::json();
}

}  // namespace mapunc::run
