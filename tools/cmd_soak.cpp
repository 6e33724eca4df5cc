// `mapunc soak`: the pipeline for a long time on a looped drive with faults
// injected, measured from outside (run/soak_supervisor.hpp), written as
// OUT/soak.json, OUT/soak.csv and three plots. This file parses the options
// and calls the pieces in run/ in order.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/args.hpp"
#include "dds/shutdown.hpp"
#include "run/format_double.hpp"
#include "run/run_drive.hpp"
#include "run/soak_duration.hpp"
#include "run/soak_options.hpp"
#include "run/soak_plan.hpp"
#include "run/soak_plots.hpp"
#include "run/soak_report.hpp"
#include "run/soak_supervisor.hpp"
#include "tools/command_registry.hpp"
#include "tools/run_args.hpp"

namespace mapunc::tools {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHelp =
    "usage: mapunc soak --drive DIR --duration D [--faults PLAN.yaml] [--rate R] --out DIR\n"
    "\n"
    "Soak test: mapunc-predictor, mapunc-mapper and mapunc-bridge as processes (as `mapunc\n"
    "run` starts them) on a private DDS domain, the drive looped without end, for D (3600s,\n"
    "60m, 1h). Carries out the fault plan (kill, stop, restart_bridge, drop_camera, corrupt,\n"
    "clock_jump; docs/robustness.md), observes every topic (rate, samples lost, late,\n"
    "end-to-end latency), samples each process every second (RSS, CPU, threads, open\n"
    "files), and writes OUT/soak.json, per-minute rows in OUT/soak.csv and OUT/rss.png,\n"
    "OUT/latency.png, OUT/rates.png. Ctrl-C writes them for the time so far. Exit 0 when\n"
    "soak.json says ok, 1 when not, 130 when interrupted.\n"
    "\n"
    "options:\n"
    "  --drive DIR             recorded drive (nuScenes layout; generated when DIR holds none)\n"
    "  --duration D            how long: 3600s, 60m, 1h (seconds without a unit)\n"
    "  --faults PLAN.yaml      fault plan (default <repo>/configs/soak_faults.yaml), its times\n"
    "                          scaled to D\n"
    "  --rate R                replay speed (default 1: real time)\n"
    "  --out DIR               results, logs and the configs as used\n"
    "  --version V             the drive's version directory (default: the only one)\n"
    "  --domain-id N           DDS domain (default: private, from the process id)\n"
    "  --config-dir DIR        service configs (default <repo>/configs)\n"
    "  --bin-dir DIR           service executables (default: this executable's directory)\n"
    "  --startup-timeout-s S   wait this long for the services to come up (default 60)\n"
    "  --stop-timeout-s S      SIGTERM -> SIGKILL grace per process (default 10)\n"
    "  --progress-s S          a progress line this often (default 10)\n";

run::SoakOptions ParseOptions(const Args& args) {
  run::SoakOptions o;
  const std::string out = args.Required("out");
  o.run = ParseRunBasics(args, out);
  o.duration_s = run::ParseDuration(args.Required("duration"));
  o.plan_path = fs::absolute(args.Get("faults", o.run.config_dir + "/soak_faults.yaml")).string();
  o.progress_period_s = args.Double("progress-s", 10.0);
  if (!(o.progress_period_s > 0)) throw ArgError("--progress-s must be > 0");
  return o;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f.good()) throw std::runtime_error("cannot write " + path);
}

// One line for a log's tail: what made the soak not ok.
std::string Verdict(const nlohmann::json& j) {
  uint64_t lost = 0;
  for (const auto& [topic, n] : j["lost"].items()) lost += n.get<uint64_t>();
  int slow = 0;
  std::string slow_list;
  for (const auto& f : j["faults"]) {
    const bool ok =
        !f["recovered_s"].is_null() && !f["ends_s"].is_null() &&
        f["recovered_s"].get<double>() - f["ends_s"].get<double>() <= run::kRecoveryLimitS;
    if (!ok)
      ++slow,
          slow_list += " " + f["kind"].get<std::string>() + ":" + f["target"].get<std::string>();
  }
  return std::string("ok ") + (j["ok"].get<bool>() ? "true" : "false") + ": " +
         run::FormatDouble("%.1f", j["duration_s"].get<double>()) + " s, crashes " +
         std::to_string(j["crashes"].get<int>()) + ", lost outside faults " + std::to_string(lost) +
         ", faults " + std::to_string(j["faults"].size()) + ", not recovered within 2 s " +
         std::to_string(slow) + slow_list;
}

int SoakCommand(int argc, char** argv) {
  std::vector<std::string> flags = RunBasicFlags();
  flags.insert(flags.end(), {"duration", "faults", "progress-s"});
  Args args(argc, argv, flags, {});
  if (args.Help()) {
    std::printf("%s", kHelp);
    return 0;
  }
  run::SoakOptions o = ParseOptions(args);
  const run::FaultPlan plan = run::ScaleFaultPlan(run::LoadFaultPlan(o.plan_path), o.duration_s);
  dds::InstallShutdownHandlers();
  run::EnsureDrive(&o.run);
  fs::create_directories(o.run.out + "/logs");
  std::fprintf(
      stderr,
      "mapunc soak: drive %s (%s), %g s at rate %g, %zu faults from %s, domain %d, results in %s\n",
      o.run.drive.c_str(), o.run.version.c_str(), o.duration_s, o.run.rate, plan.faults.size(),
      o.plan_path.c_str(), o.run.domain_id, o.run.out.c_str());

  run::SoakRecord record;
  std::string error;
  const auto write = [&o](const run::SoakRecord& r) {
    WriteText(o.run.out + "/soak.json", run::BuildSoakJson(r).dump(2) + "\n");
    WriteText(o.run.out + "/soak.csv", run::BuildSoakCsv(r));
  };
  const bool ran = run::SuperviseSoak(o, plan, &record, &error, write);
  const nlohmann::json j = run::BuildSoakJson(record);
  write(record);
  for (const auto& p : run::DrawSoakPlots(record, o.run.out))
    std::fprintf(stderr, "mapunc soak: wrote %s\n", p.c_str());
  std::fprintf(stderr, "mapunc soak: wrote %s/soak.json and soak.csv\n", o.run.out.c_str());
  if (!ran) {
    std::fprintf(stderr, "mapunc soak: %s\n", error.c_str());
    return 1;
  }
  std::fprintf(stderr, "%s", run::DescribeFaults(record).c_str());
  std::fprintf(stderr, "mapunc soak: %s\n", Verdict(j).c_str());
  if (dds::ShutdownRequested()) return 130;
  return j["ok"].get<bool>() ? 0 : 1;
}

RegisterCommand reg("soak", "hours of the pipeline on a looped drive, faults injected, measured",
                    SoakCommand);

}  // namespace
}  // namespace mapunc::tools
