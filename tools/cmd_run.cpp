// `mapunc run`: the whole job on a recorded drive. Starts mapunc-predictor,
// mapunc-mapper and mapunc-bridge as separate processes on a private DDS
// domain (loopback profile), records the map, predictions, health, tracks and
// ego state while the drive plays, stops every process at the end (or on
// Ctrl-C), then scores the recording (`mapunc eval map|prediction`), reruns the
// predictor core offline without map uncertainty on the same inputs (the
// ablation), draws figures and writes RUN_DIR/summary.json.
//
// Data flow of one run:
//   drive -> bridge -> cameras/tracks/ego -> mapper -> map -> predictor -> predictions
//                                    \___________ recorder (this process) ___________/
//
// This file parses the options and calls the pieces in run/ in order.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/args.hpp"
#include "dds/shutdown.hpp"
#include "recording/bag.hpp"
#include "run/format_double.hpp"
#include "run/json_file.hpp"
#include "run/recording_readback.hpp"
#include "run/run_drive.hpp"
#include "run/run_html_report.hpp"
#include "run/run_options.hpp"
#include "run/run_report.hpp"
#include "run/run_scoring.hpp"
#include "run/run_summary.hpp"
#include "run/service_supervision.hpp"
#include "tools/command_registry.hpp"
#include "tools/run_args.hpp"

namespace mapunc::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kHelp =
    "usage: mapunc run --drive DIR [--out RUN_DIR] [--rate R | --lockstep] [--domain-id N]\n"
    "\n"
    "Runs the pipeline over DDS on a recorded drive: mapunc-bridge, mapunc-mapper and\n"
    "mapunc-predictor as separate processes (siblings of this executable) with the\n"
    "loopback DDS profile on a private domain; records mapunc/map, mapunc/predictions,\n"
    "mapunc/health, mapunc/tracks and mapunc/ego_state into RUN_DIR/recording.db3 (and\n"
    "RUN_DIR/recording.mcap for Foxglove) while the drive plays; stops every process at\n"
    "the end (Ctrl-C: SIGTERM, then SIGKILL after --stop-timeout-s); scores the maps and\n"
    "predictions, reruns the predictor core offline with use_map_uncertainty false on the\n"
    "same maps and tracks (the ablation), draws figures and writes RUN_DIR/summary.json\n"
    "and RUN_DIR/index.html (the report for a browser). When DIR holds no drive, it is\n"
    "generated first (`mapunc synth --preset default`).\n"
    "\n"
    "options:\n"
    "  --drive DIR             recorded drive (nuScenes layout)\n"
    "  --version V             its version directory (default: the only one in DIR)\n"
    "  --out RUN_DIR           results (default runs/<UTC time>)\n"
    "  --rate R                replay speed: 1 real time (default), 2 twice as fast, 0 flat out\n"
    "  --lockstep              bridge waits for the pipeline each cycle (deterministic)\n"
    "  --domain-id N           DDS domain (default: private, from the process id)\n"
    "  --config-dir DIR        service configs (default <repo>/configs)\n"
    "  --bin-dir DIR           service executables (default: this executable's directory)\n"
    "  --scene NAME            replay only this scene (repeatable)\n"
    "  --startup-timeout-s S   wait this long for the services to come up (default 60)\n"
    "  --stop-timeout-s S      SIGTERM -> SIGKILL grace per process (default 10)\n"
    "  --max-duration-s S      stop the replay after S seconds (default: the whole drive)\n"
    "  --no-figures            skip the figures\n"
    "  --no-ablation           skip the offline rerun without map uncertainty\n"
    "  --security DIR          run secured (DDS Security) with the identities of\n"
    "                          `mapunc security init --out DIR`: each service its own, the\n"
    "                          recorder the read-only observer; profile localhost-secure.xml\n"
    "  --dds-naming native|ros2  topic/type names on DDS: native (default) or as ROS 2\n"
    "                          names them (rt/mapunc/map, mapunc::msg::dds_::<Type>_)\n";

run::RunOptions ParseOptions(const Args& args) {
  if (args.Has("lockstep") && args.Has("rate"))
    throw ArgError("--rate and --lockstep exclude each other");
  run::RunOptions o = ParseRunBasics(args, "runs/" + UtcStamp());
  o.scenes = args.All("scene");
  o.lockstep = args.Has("lockstep");
  o.max_duration_s = args.Double("max-duration-s", 0.0);
  if (args.Has("security")) {
    o.security_dir = fs::absolute(args.Get("security")).lexically_normal().string();
    if (!fs::is_directory(o.security_dir))
      throw ArgError("--security " + o.security_dir +
                     ": no such directory (make it with `mapunc security init --out DIR`)");
  }
  if (args.Has("dds-naming")) {
    try {
      o.naming = dds::ParseTopicNaming(args.Get("dds-naming"), "--dds-naming");
    } catch (const std::invalid_argument& e) {
      throw ArgError(e.what());
    }
  }
  o.figures = !args.Has("no-figures");
  o.ablation = !args.Has("no-ablation");
  return o;
}

// 130 after Ctrl-C, 1 when a service failed or did not stop cleanly.
int ExitCode(const run::SupervisionOutcome& live, const std::string& bag_path) {
  if (live.interrupted) {
    std::fprintf(stderr, "mapunc run: interrupted; partial recording in %s\n", bag_path.c_str());
    return 130;
  }
  if (live.failed) {
    std::fprintf(stderr, "mapunc run: %s\n", live.failure.c_str());
    return 1;
  }
  for (const auto& p : live.processes)
    if (!p.Clean()) {
      std::fprintf(stderr, "mapunc run: mapunc-%s did not stop cleanly (%s)\n", p.name.c_str(),
                   p.status.Describe().c_str());
      return 1;
    }
  return 0;
}

int RunCommand(int argc, char** argv) {
  std::vector<std::string> flags = RunBasicFlags();
  flags.insert(flags.end(), {"scene", "max-duration-s", "security", "dds-naming"});
  Args args(argc, argv, flags, {"lockstep", "no-figures", "no-ablation"});
  if (args.Help()) {
    std::printf("%s", kHelp);
    return 0;
  }
  run::RunOptions o = ParseOptions(args);
  dds::InstallShutdownHandlers();
  run::EnsureDrive(&o);
  fs::create_directories(o.out + "/logs");
  const std::string bag_path = o.out + "/recording.db3";
  std::fprintf(stderr, "mapunc run: drive %s (%s), domain %d, %s, results in %s\n", o.drive.c_str(),
               o.version.c_str(), o.domain_id,
               o.lockstep ? "lockstep" : ("rate " + run::FormatDouble("%g", o.rate)).c_str(),
               o.out.c_str());

  const run::SupervisionOutcome live = run::SuperviseServices(o, bag_path);
  const run::RecordedTraffic rec = run::ReadRecordedTraffic(BagReader(bag_path), live.cameras);

  run::SummaryInputs in;
  in.recording = bag_path;
  in.live = &live;
  in.recorded = &rec;
  in.camera_rates = run::RecordedCameraRates(o);
  in.bridge_summary = run::LoadJsonOrNull(o.out + "/bridge_summary.json");
  json s = run::BuildRunSummary(o, in);
  // map.* and prediction.* appear only when they were scored (a failed
  // evaluation leaves map_error / prediction_error instead).
  if (run::WorthScoring(live, rec)) run::ScoreRun(o, bag_path, rec, &s);

  {
    std::ofstream f(o.out + "/summary.json");
    f << s.dump(2) << "\n";
  }
  run::PrintRunReport(s, stdout);
  std::fprintf(stderr, "mapunc run: report in %s\n", run::WriteHtmlReport(s, o.out).c_str());
  std::printf("\nsummary: %s/summary.json   recording: %s\n", o.out.c_str(), bag_path.c_str());
  return ExitCode(live, bag_path);
}

RegisterCommand reg("run", "the whole pipeline over DDS on a drive: record, score, draw",
                    RunCommand);

}  // namespace
}  // namespace mapunc::tools
