#include "run/evaluation_subcommands.hpp"

#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>

#include "run/json_file.hpp"

namespace mapunc::run {
namespace {

// The last line of the log that says "error: ...", from the error on; empty when none does.
std::string LastErrorLine(const std::string& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    const size_t at = line.find("error: ");
    if (at != std::string::npos) last = line.substr(at + 7);
  }
  return last;
}

}  // namespace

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
  if (!process_) {
    failure_ = "`mapunc " + what_ + "` could not be started";
    return false;
  }
  const auto s = process_->WaitFor(std::chrono::hours(1));
  if (s && s->Success()) return true;
  const std::string said = LastErrorLine(log_);
  failure_ = said.empty() ? "`mapunc " + what_ + "` failed; see " + log_ : said;
  std::fprintf(stderr, "mapunc run: `mapunc %s` failed (%s)%s; see %s\n", what_.c_str(),
               s ? s->Describe().c_str() : "timeout", said.empty() ? "" : (": " + said).c_str(),
               log_.c_str());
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
