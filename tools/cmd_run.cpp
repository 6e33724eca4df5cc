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
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/args.hpp"
#include "common/camera_model.hpp"
#include "common/config_reader.hpp"
#include "common/time.hpp"
#include "dds/bag_io.hpp"
#include "dds/dds_options.hpp"
#include "dds/msg_text.hpp"
#include "dds/participant.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"
#include "drive/nuscenes_drive.hpp"
#include "pipeline/child_process.hpp"
#include "pipeline/run_figures.hpp"
#include "pipeline/run_stats.hpp"
#include "predictor_service/service_options.hpp"
#include "recording/bag.hpp"
#include "tools/command_registry.hpp"
#include "tools/run_ablation.hpp"

namespace mapunc::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using pipeline::ChildProcess;
constexpr int kNumCameras = 6;  // kCameraChannels (common/camera_model.hpp)

constexpr const char* kHelp =
    "usage: mapunc run --drive DIR [--out RUN_DIR] [--rate R | --lockstep] [--domain-id N]\n"
    "\n"
    "Runs the pipeline over DDS on a recorded drive: mapunc-bridge, mapunc-mapper and\n"
    "mapunc-predictor as separate processes (siblings of this executable) with the\n"
    "loopback DDS profile on a private domain; records mapunc/map, mapunc/predictions,\n"
    "mapunc/health, mapunc/tracks and mapunc/ego_state into RUN_DIR/recording.db3 while\n"
    "the drive plays; stops every process at the end (Ctrl-C: SIGTERM, then SIGKILL after\n"
    "--stop-timeout-s); scores the maps and predictions, reruns the predictor core offline\n"
    "with use_map_uncertainty false on the same maps and tracks (the ablation), draws\n"
    "figures and writes RUN_DIR/summary.json. When DIR holds no drive, it is generated\n"
    "first (`mapunc synth --preset default`).\n"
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
    "  --no-ablation           skip the offline rerun without map uncertainty\n";

// ---------------------------------------------------------------- set-up

struct RunOptions {
  std::string drive, version, out, config_dir, bin_dir, self;
  std::vector<std::string> scenes;
  double rate = 1.0;
  bool lockstep = false;
  int domain_id = 0;
  double startup_timeout_s = 60, stop_timeout_s = 10, max_duration_s = 0;
  bool figures = true, ablation = true;
};

std::string UtcStamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", &tm);
  return buf;
}

std::string FindVersion(const std::string& dataroot) {
  std::vector<std::string> found;
  if (fs::is_directory(dataroot))
    for (const auto& e : fs::directory_iterator(dataroot))
      if (e.is_directory() && fs::exists(e.path() / "scene.json"))
        found.push_back(e.path().filename().string());
  std::sort(found.begin(), found.end());
  return found.size() == 1 ? found[0] : (found.empty() ? "" : "?");
}

// Generates the default drive into `dir` when no drive is there.
void EnsureDrive(RunOptions& o) {
  std::string v = o.version.empty() ? FindVersion(o.drive) : o.version;
  if (v == "?") throw ArgError("drive " + o.drive + " holds several versions: pass --version");
  if (!v.empty() && fs::exists(fs::path(o.drive) / v / "scene.json")) {
    o.version = v;
    return;
  }
  std::fprintf(stderr, "mapunc run: no drive in %s: generating the default one\n", o.drive.c_str());
  fs::create_directories(fs::path(o.drive).parent_path().empty() ? fs::path(".")
                                                                 : fs::path(o.drive).parent_path());
  ChildProcess synth("synth", {o.self, "synth", "--out", o.drive, "--preset", "default"}, "");
  const auto s = synth.WaitFor(std::chrono::hours(2));
  if (!s || !s->Success())
    throw std::runtime_error("mapunc synth --out " + o.drive + " failed (" +
                             (s ? s->Describe() : "timeout") + ")");
  std::ofstream(fs::path(o.drive) / ".complete").put('\n');
  o.version = FindVersion(o.drive);
  if (o.version.empty() || o.version == "?")
    throw std::runtime_error("the generated drive in " + o.drive + " has no single version");
}

RunOptions ParseOptions(const Args& args) {
  RunOptions o;
  // Subcommands run this very executable (the same build even if the file is
  // replaced while the run goes on).
  o.self = "/proc/self/exe";
  o.drive = fs::absolute(args.Required("drive")).lexically_normal().string();
  o.version = args.Get("version");
  o.out = fs::absolute(args.Get("out", "runs/" + UtcStamp())).lexically_normal().string();
  o.bin_dir = args.Get("bin-dir", pipeline::ExecutableDir());
  std::string repo =
      fs::weakly_canonical(fs::path(pipeline::ExecutableDir()) / ".." / "..").string();
  std::string config_default = repo + "/configs";
  if (!fs::exists(config_default + "/mapper.yaml") && fs::exists("configs/mapper.yaml"))
    config_default = fs::absolute("configs").string();
  o.config_dir = args.Get("config-dir", config_default);
  o.scenes = args.All("scene");
  o.lockstep = args.Has("lockstep");
  if (o.lockstep && args.Has("rate")) throw ArgError("--rate and --lockstep exclude each other");
  o.rate = args.Double("rate", 1.0);
  if (!(o.rate >= 0.0)) throw ArgError("--rate must be >= 0");
  o.domain_id =
      args.Has("domain-id") ? args.Int("domain-id", 0) : 150 + static_cast<int>(::getpid() % 80);
  if (o.domain_id < 0 || o.domain_id > dds::kMaxDomainId)
    throw ArgError("--domain-id must be in 0.." + std::to_string(dds::kMaxDomainId));
  o.startup_timeout_s = args.Double("startup-timeout-s", 60.0);
  o.stop_timeout_s = args.Double("stop-timeout-s", 10.0);
  o.max_duration_s = args.Double("max-duration-s", 0.0);
  o.figures = !args.Has("no-figures");
  o.ablation = !args.Has("no-ablation");
  return o;
}

// ---------------------------------------------------------------- live part

// What this process sees of the cameras: publish time per image stamp (for the
// end-to-end latency) and arrivals (for the rates). Images are not stored.
struct CameraRecord {
  int channel = 0;
  int64_t stamp_ns = 0, publish_ns = 0, receive_ns = 0;
  uint32_t seq = 0;
  std::string producer;
};

struct LiveHealth {
  std::string state = "-";
  float p50_ms = 0, p99_ms = 0;
  uint64_t outputs = 0;
  std::string last_error;
};

class LiveRun {
 public:
  LiveRun(const RunOptions& o, const std::string& bag_path)
      : bag_(bag_path),
        participant_(MakeDds(o), "mapunc_run"),
        mono_to_wall_(WallNowNs() - MonoNowNs()) {
    recorder_ = std::make_unique<dds::BagRecorder>(
        participant_, bag_,
        std::vector<std::string>{dds::kMapTopic, dds::kPredictionsTopic, dds::kHealthTopic,
                                 dds::kTracksTopic, dds::kEgoStateTopic},
        1024);
    for (int c = 0; c < kNumCameras; ++c)
      cameras_.push_back(participant_.CreateReader<msg::CameraImage>(
          dds::CameraImageTopic(kCameraChannels[c]), nullptr, 64));
    health_ = participant_.CreateReader<msg::ServiceHealth>(dds::kHealthTopic, nullptr, 64);
  }

  static dds::DdsOptions MakeDds(const RunOptions& o) {
    dds::DdsOptions d;
    d.domain_id = o.domain_id;
    d.profiles_file = dds::ResolveProfilesFile("configs/dds/localhost.xml");
    d.participant_profile = "mapunc_localhost";
    return d;
  }

  void Poll(std::chrono::milliseconds timeout) {
    recorder_->Poll(timeout);
    for (int c = 0; c < kNumCameras; ++c)
      while (auto r = cameras_[c]->TakeReceived()) {
        CameraRecord rec;
        rec.channel = c;
        rec.stamp_ns = r->sample.header().stamp_ns();
        rec.publish_ns = r->sample.header().publish_time_ns();
        rec.receive_ns = r->receive_mono_ns + mono_to_wall_;
        rec.seq = r->sample.header().seq();
        rec.producer = r->sample.header().producer().to_string();
        camera_records_.push_back(std::move(rec));
      }
    while (auto h = health_->Take()) {
      LiveHealth& l = health_by_service_[h->service().to_string()];
      l.state = dds::HealthStateName(h->state());
      l.p50_ms = h->latency_p50_ms();
      l.p99_ms = h->latency_p99_ms();
      l.outputs = h->outputs_published();
      l.last_error = h->last_error().to_string();
    }
  }

  uint64_t Written(const std::string& topic) const {
    for (const auto& s : recorder_->Stats())
      if (s.topic == topic) return s.written;
    return 0;
  }
  uint64_t Matched(const std::string& topic) const {
    for (const auto& s : recorder_->Stats())
      if (s.topic == topic) return s.matched;
    return 0;
  }
  std::vector<dds::RecordedTopicStats> Stats() const { return recorder_->Stats(); }
  const std::map<std::string, LiveHealth>& health() const { return health_by_service_; }
  const std::vector<CameraRecord>& cameras() const { return camera_records_; }
  std::vector<dds::EndpointStats> CameraStats() const {
    std::vector<dds::EndpointStats> s;
    for (const auto& c : cameras_) s.push_back(c->Stats());
    return s;
  }
  /// Stores what is still queued and flushes the recording.
  void Finish() {
    Poll(std::chrono::milliseconds(0));
    recorder_.reset();
    bag_.Flush();
  }

 private:
  BagWriter bag_;
  dds::Participant participant_;
  int64_t mono_to_wall_;
  std::unique_ptr<dds::BagRecorder> recorder_;
  std::vector<std::unique_ptr<dds::Reader<msg::CameraImage>>> cameras_;
  std::unique_ptr<dds::Reader<msg::ServiceHealth>> health_;
  std::vector<CameraRecord> camera_records_;
  std::map<std::string, LiveHealth> health_by_service_;
};

struct ProcessReport {
  std::string name;
  pipeline::ExitStatus status;
  bool killed = false;
  bool stopped_by_us = false;
  bool Clean() const {
    // A service asked to stop should exit 0; the bridge ends on its own with 0.
    return !killed && status.Success();
  }
};

// configs/<svc>.yaml with one value changed, written into the run directory
// (the shipped file stays as it is); returns its path.
std::string WriteConfigOverride(const RunOptions& o, const std::string& svc,
                                const std::string& section, const std::string& key, double value) {
  YAML::Node root = YAML::LoadFile(o.config_dir + "/" + svc + ".yaml");
  root[section][key] = value;
  const std::string path = o.out + "/" + svc + ".yaml";
  std::ofstream out(path);
  out << "# configs/" << svc << ".yaml as mapunc run uses it (" << section << "." << key << ": "
      << value << ")\n"
      << YAML::Dump(root) << "\n";
  return path;
}

// The bridge's config for a run: configs/bridge.yaml with one change, it waits
// (up to 10 s) until every camera topic has a reader before it publishes, so
// the first images and tracks are not sent before discovery has matched the
// mapper, the predictor and the recorder (a vehicle's sensor stand-in does not
// wait: the shipped config says 0).
std::string WriteBridgeConfig(const RunOptions& o) {
  return WriteConfigOverride(o, "bridge", "bridge", "wait_for_subscribers_s", 10.0);
}

// In lockstep the bridge holds the next cycle until the prediction of this
// one is out, so no newer map can come: a tracks message must not wait for one.
std::string WriteLockstepPredictorConfig(const RunOptions& o) {
  return WriteConfigOverride(o, "predictor", "service", "map_wait_ms", 0.0);
}

std::vector<std::string> ServiceArgs(const RunOptions& o, const std::string& svc) {
  std::string config = o.config_dir + "/" + svc + ".yaml";
  if (svc == "bridge") config = WriteBridgeConfig(o);
  if (svc == "predictor" && o.lockstep) config = WriteLockstepPredictorConfig(o);
  return {o.bin_dir + "/mapunc-" + svc, "--config", config, "--domain-id",
          std::to_string(o.domain_id)};
}

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

struct LiveOutcome {
  bool interrupted = false;
  bool failed = false;
  std::string failure;
  double wall_s = 0;
  std::vector<ProcessReport> processes;
  std::vector<CameraRecord> cameras;
  std::vector<dds::RecordedTopicStats> recorder_stats;
  std::vector<dds::EndpointStats> camera_stats;
};

LiveOutcome RunLive(const RunOptions& o, const std::string& bag_path) {
  LiveOutcome out;
  const std::string logs = o.out + "/logs";
  LiveRun live(o, bag_path);
  std::vector<std::unique_ptr<ChildProcess>> children;
  auto start = [&](const std::string& svc, std::vector<std::string> extra) {
    std::vector<std::string> argv = ServiceArgs(o, svc);
    argv.insert(argv.end(), extra.begin(), extra.end());
    std::fprintf(stderr, "mapunc run: starting mapunc-%s (log %s/%s.log)\n", svc.c_str(),
                 logs.c_str(), svc.c_str());
    children.push_back(std::make_unique<ChildProcess>(svc, argv, logs + "/" + svc + ".log"));
    return children.back().get();
  };
  auto stop_all = [&]() {
    // SIGTERM to every service at once, then reap each (SIGKILL after the timeout).
    for (auto& c : children) c->Signal(SIGTERM);
    for (auto& c : children) {
      ProcessReport r;
      r.name = c->name();
      r.stopped_by_us = c->Running();
      r.status = c->Stop(std::chrono::milliseconds(static_cast<int64_t>(o.stop_timeout_s * 1000)),
                         &r.killed);
      std::fprintf(stderr, "mapunc run: mapunc-%s %s%s\n", r.name.c_str(),
                   r.status.Describe().c_str(), r.killed ? " (SIGKILL after timeout)" : "");
      out.processes.push_back(r);
    }
    children.clear();
  };
  // A service that ended by itself (not because Ctrl-C reached the whole
  // process group, which stops the services too).
  auto failed_child = [&]() -> ChildProcess* {
    if (dds::ShutdownRequested()) return nullptr;
    for (auto& c : children)
      if (c->name() != "bridge" && !c->Running()) return c.get();
    return nullptr;
  };

  const int64_t t0 = MonoNowNs();
  try {
    start("predictor", {});
    start("mapper", {});
    // Ready when both services' writers are matched by the recorder.
    const int64_t deadline = t0 + static_cast<int64_t>(o.startup_timeout_s * 1e9);
    while (!(live.Matched(dds::kMapTopic) > 0 && live.Matched(dds::kPredictionsTopic) > 0)) {
      live.Poll(std::chrono::milliseconds(50));
      if (dds::ShutdownRequested()) break;
      if (ChildProcess* c = failed_child())
        throw std::runtime_error("mapunc-" + c->name() + " ended during start-up (" +
                                 c->status()->Describe() + "); see " + logs + "/" + c->name() +
                                 ".log");
      if (MonoNowNs() > deadline)
        throw std::runtime_error("mapper and predictor did not come up within " +
                                 Fmt("%.0f", o.startup_timeout_s) + " s; see " + logs);
    }
    // Let their readers finish discovery of each other before images flow.
    for (int i = 0; i < 10 && !dds::ShutdownRequested(); ++i)
      live.Poll(std::chrono::milliseconds(50));

    std::vector<std::string> bridge_args = {"--dataroot",     o.drive,
                                            "--version",      o.version,
                                            "--summary-json", o.out + "/bridge_summary.json"};
    if (o.lockstep) {
      bridge_args.push_back("--lockstep");
    } else {
      bridge_args.push_back("--rate");
      bridge_args.push_back(Fmt("%g", o.rate));
    }
    for (const auto& s : o.scenes) bridge_args.insert(bridge_args.end(), {"--scene", s});
    ChildProcess* bridge = dds::ShutdownRequested() ? nullptr : start("bridge", bridge_args);

    const int64_t play_start = MonoNowNs();
    int64_t next_progress = play_start + 2'000'000'000LL;
    while (bridge && !dds::ShutdownRequested()) {
      live.Poll(std::chrono::milliseconds(50));
      if (!bridge->Running()) break;
      if (ChildProcess* c = failed_child()) {
        out.failed = true;
        out.failure = "mapunc-" + c->name() + " ended during the run (" + c->status()->Describe() +
                      "); see " + logs + "/" + c->name() + ".log";
        break;
      }
      const int64_t now = MonoNowNs();
      if (o.max_duration_s > 0 && now - play_start > o.max_duration_s * 1e9) break;
      if (now >= next_progress) {
        next_progress += 2'000'000'000LL;
        std::string line = "mapunc run: " + Fmt("%6.1f", (now - play_start) / 1e9) + " s  maps " +
                           std::to_string(live.Written(dds::kMapTopic)) + "  predictions " +
                           std::to_string(live.Written(dds::kPredictionsTopic)) + "  tracks " +
                           std::to_string(live.Written(dds::kTracksTopic)) + "  images " +
                           std::to_string(live.cameras().size());
        for (const auto& [svc, h] : live.health())
          line += "  | " + svc + " " + h.state + " " + Fmt("%.1f", h.p50_ms) + " ms";
        std::fprintf(stderr, "%s\n", line.c_str());
      }
    }
    if (bridge && !bridge->Running() && !dds::ShutdownRequested() && !out.failed) {
      std::fprintf(stderr, "mapunc run: drive finished (bridge %s); draining the pipeline\n",
                   bridge->status()->Describe().c_str());
      // The last map and predictions are still on their way: wait until
      // nothing new arrives for 0.5 s (at most 5 s).
      const int64_t drain_end = MonoNowNs() + 5'000'000'000LL;
      uint64_t last = 0;
      int64_t last_change = MonoNowNs();
      while (MonoNowNs() < drain_end && !dds::ShutdownRequested()) {
        live.Poll(std::chrono::milliseconds(50));
        const uint64_t n = live.Written(dds::kMapTopic) + live.Written(dds::kPredictionsTopic);
        if (n != last) last = n, last_change = MonoNowNs();
        if (MonoNowNs() - last_change > 500'000'000LL) break;
      }
    }
  } catch (const std::exception& e) {
    out.failed = true;
    out.failure = e.what();
  }
  out.interrupted = dds::ShutdownRequested();
  if (out.interrupted) std::fprintf(stderr, "mapunc run: interrupted: stopping every process\n");
  stop_all();
  out.recorder_stats = live.Stats();
  out.camera_stats = live.CameraStats();
  live.Finish();
  out.cameras = live.cameras();
  out.wall_s = (MonoNowNs() - t0) / 1e9;
  return out;
}

// ---------------------------------------------------------------- analysis

struct Recorded {
  std::map<std::string, std::vector<pipeline::Arrival>> arrivals;  // per topic
  pipeline::LatencyInputs latency;
  struct Request {
    int64_t stamp_ns, map_stamp_ns, tracks_stamp_ns;
  };
  std::vector<Request> requests;
  std::map<std::string, std::vector<pipeline::HealthLatencyReport>> health_latency;  // per service
  std::map<std::string, std::map<std::string, int64_t>> health_states;
  std::map<std::string, std::string> health_last_error;
  std::map<std::string, int64_t> undecodable;
};

template <class T>
void CollectArrivals(const BagReader& bag, const std::string& topic, Recorded* r,
                     const std::function<void(const T&, const BagMessage&)>& more = nullptr) {
  r->undecodable[topic] += dds::ForEachSample<T>(bag, topic, [&](const T& s, const BagMessage& m) {
    auto& h = const_cast<T&>(s).header();
    r->arrivals[topic].push_back({m.receive_time_ns, h.producer().to_string(), h.seq()});
    if (more) more(s, m);
  });
}

Recorded ReadRecording(const std::string& bag_path, const std::vector<CameraRecord>& cameras) {
  Recorded r;
  BagReader bag(bag_path);
  CollectArrivals<msg::ProbVectorMap>(
      bag, dds::kMapTopic, &r, [&](const msg::ProbVectorMap& m, const BagMessage&) {
        r.latency.map_inputs[m.header().stamp_ns()] = m.header().input_stamps_ns();
        r.latency.map_publish_ns[m.header().stamp_ns()] = m.header().publish_time_ns();
      });
  CollectArrivals<msg::PredictedTrajectories>(
      bag, dds::kPredictionsTopic, &r,
      [&](const msg::PredictedTrajectories& p, const BagMessage& m) {
        const auto& in = p.header().input_stamps_ns();
        const int64_t map_stamp = p.map_used() && !in.empty() ? in[0] : 0;
        const int64_t tracks_stamp = in.size() >= 2 ? in[1] : p.header().stamp_ns();
        r.latency.predictions.push_back({m.receive_time_ns, map_stamp});
        r.requests.push_back({p.header().stamp_ns(), map_stamp, tracks_stamp});
      });
  CollectArrivals<msg::TrackedObjects>(bag, dds::kTracksTopic, &r);
  CollectArrivals<msg::EgoState>(bag, dds::kEgoStateTopic, &r);
  CollectArrivals<msg::ServiceHealth>(
      bag, dds::kHealthTopic, &r, [&](const msg::ServiceHealth& h, const BagMessage&) {
        const std::string svc = h.service().to_string();
        if (std::isfinite(h.latency_p50_ms()) && h.latency_p50_ms() > 0.0f)
          r.health_latency[svc].push_back(
              {h.outputs_published(), h.latency_p50_ms(), h.latency_p99_ms()});
        ++r.health_states[svc][dds::HealthStateName(h.state())];
        if (h.last_error().size() > 0) r.health_last_error[svc] = h.last_error().to_string();
      });
  for (const auto& c : cameras) {
    auto [it, fresh] = r.latency.camera_publish_ns.emplace(c.stamp_ns, c.publish_ns);
    if (!fresh) it->second = std::min(it->second, c.publish_ns);
    r.arrivals[dds::CameraImageTopic(kCameraChannels[c.channel])].push_back(
        {c.receive_ns, c.producer, c.seq});
  }
  return r;
}

json DistributionJson(const pipeline::Distribution& d) {
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"p50", num(d.p50)},
          {"p99", num(d.p99)},
          {"mean", num(d.mean)},
          {"max", num(d.max)},
          {"count", d.count}};
}

// Per camera channel: the recorded rate of the scenes played (frames over time).
std::map<std::string, double> RecordedCameraRates(const RunOptions& o) {
  std::map<std::string, double> rates;
  try {
    const auto drive = drive::NuScenesDrive::Load(o.drive, o.version);
    for (int c = 0; c < kNumCameras; ++c) {
      double frames = 0, span_s = 0;
      for (const auto& s : drive.scenes()) {
        if (!o.scenes.empty() &&
            std::find(o.scenes.begin(), o.scenes.end(), s.name) == o.scenes.end())
          continue;
        const auto& idx = s.FramesOfCamera(c);
        if (idx.size() < 2) continue;
        frames += static_cast<double>(idx.size() - 1);
        span_s += 1e-9 * (s.camera_frames[idx.back()].stamp_ns() -
                          s.camera_frames[idx.front()].stamp_ns());
      }
      if (span_s > 0) rates[dds::CameraImageTopic(kCameraChannels[c])] = frames / span_s;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapunc run: cannot read camera rates of the drive: %s\n", e.what());
  }
  return rates;
}

json LoadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) return json();
  try {
    return json::parse(in);
  } catch (const std::exception&) {
    return json();
  }
}

// A `mapunc` subcommand (a sibling process) running in the background, so the
// evaluations overlap each other and the ablation replay; Finish() waits.
class ToolRun {
 public:
  ToolRun(const RunOptions& o, const std::string& what, std::vector<std::string> args,
          const std::string& log)
      : what_(what), log_(log) {
    args.insert(args.begin(), o.self);
    try {
      process_ = std::make_unique<ChildProcess>(what, args, log);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mapunc run: %s\n", e.what());
    }
  }
  bool Finish() {
    if (!process_) return false;
    const auto s = process_->WaitFor(std::chrono::hours(1));
    if (s && s->Success()) return true;
    std::fprintf(stderr, "mapunc run: `mapunc %s` failed (%s); see %s\n", what_.c_str(),
                 s ? s->Describe().c_str() : "timeout", log_.c_str());
    return false;
  }

 private:
  std::string what_, log_;
  std::unique_ptr<ChildProcess> process_;
};

std::unique_ptr<ToolRun> StartEvalPrediction(const RunOptions& o, const std::string& bag,
                                             const std::string& tag) {
  return std::make_unique<ToolRun>(
      o, "eval prediction",
      std::vector<std::string>{"eval", "prediction", "--drive", o.drive, "--version", o.version,
                               "--predictions", bag, "--json",
                               o.out + "/eval_prediction_" + tag + ".json"},
      o.out + "/logs/eval_prediction_" + tag + ".log");
}

json FinishEvalPrediction(const RunOptions& o, ToolRun& run, const std::string& tag) {
  return run.Finish() ? LoadJson(o.out + "/eval_prediction_" + tag + ".json") : json();
}

// The ablation: the predictor engine replayed on the recording (run_ablation.hpp),
// once without and once with map uncertainty; both scored like the live run.
json Ablation(const RunOptions& o, const std::string& bag_path, const Recorded& rec) {
  json result;
  BagReader bag(bag_path);
  std::unordered_map<int64_t, int64_t> live_map_of_tracks;
  for (const auto& q : rec.requests) live_map_of_tracks[q.tracks_stamp_ns] = q.map_stamp_ns;
  const auto config =
      predictor_service::LoadPredictorServiceConfig(o.config_dir + "/predictor.yaml");
  std::map<std::string, std::unique_ptr<ToolRun>> evals;
  std::map<std::string, json> facts;
  for (bool use_unc : {false, true}) {
    auto c = config;
    c.predictor.use_map_uncertainty = use_unc;
    const run_ablation::ReplayResult made = run_ablation::Replay(bag, c, live_map_of_tracks);
    const std::string tag = use_unc ? "offline_with_map_uncertainty" : "without_map_uncertainty";
    const std::string path = o.out + "/predictions_" + tag + ".db3";
    {
      BagWriter out(path);
      dds::AddRegisteredTopic(out, dds::kPredictionsTopic);
      int64_t bad = 0;
      for (size_t i = 0; i < made.sets.size(); ++i)
        if (!dds::WritePredictions(out, made.sets[i], use_unc && made.map_used[i],
                                   made.sets[i].stamp_ns)
                 .ok())
          ++bad;
      if (bad)
        std::fprintf(stderr, "mapunc run: %lld offline prediction sets not stored\n",
                     static_cast<long long>(bad));
    }
    evals[tag] = StartEvalPrediction(o, path, tag);
    facts[tag] = {{"recording", path},
                  {"sets", made.sets.size()},
                  {"maps_missing", made.maps_missing},
                  {"inputs_rejected", made.rejected}};
  }
  for (auto& [tag, run] : evals) {
    json j = FinishEvalPrediction(o, *run, tag);
    if (!j.is_null()) j.update(facts[tag]);
    result[tag] = j;
  }
  return result;
}

double PctChange(const json& with, const json& without, const char* key) {
  if (!with.is_object() || !without.is_object() || !with.contains(key) || !without.contains(key) ||
      !with[key].is_number() || !without[key].is_number())
    return std::nan("");
  const double w = with[key], wo = without[key];
  return wo != 0.0 ? 100.0 * (w - wo) / wo : std::nan("");
}

// ---------------------------------------------------------------- report

void PrintTable(const json& s) {
  std::printf("\n%-34s %9s %9s %8s %6s %6s %8s\n", "topic", "nominal", "achieved", "messages",
              "lost", "late", "dropped");
  for (const auto& [topic, r] : s["rates"].items())
    std::printf(
        "%-34s %9.2f %9.2f %8lld %6lld %6lld %8lld\n", topic.c_str(), r.value("nominal_hz", 0.0),
        r.value("achieved_hz", 0.0), static_cast<long long>(r.value("messages", 0)),
        static_cast<long long>(r.value("lost", 0)), static_cast<long long>(r.value("late", 0)),
        static_cast<long long>(r.value("dropped", 0)));
  auto ms = [](const json& d, const char* k) {
    return d.contains(k) && d[k].is_number() ? Fmt("%8.1f", d[k].get<double>())
                                             : std::string("       -");
  };
  std::printf("\n%-34s %8s %8s %s\n", "latency (ms)", "p50", "p99", "  first 100 cycles: p99");
  for (const char* k : {"end_to_end", "mapper", "predictor"}) {
    const json& d = s["latency_ms"][k];
    const std::string startup = d.contains("startup_p99") ? "  " + ms(d, "startup_p99") : "";
    std::printf("%-34s %s %s%s\n", k, ms(d, "p50").c_str(), ms(d, "p99").c_str(), startup.c_str());
  }
  const json m = s.value("map", json());
  if (m.is_object() && m.contains("mAP")) {
    std::printf("\nmap: mAP %.3f", m.value("mAP", 0.0));
    if (m.contains("calibration"))
      std::printf("  coverage_50 %.3f  coverage_90 %.3f  NLL %.3f",
                  m["calibration"].value("coverage_50", 0.0),
                  m["calibration"].value("coverage_90", 0.0), m["calibration"].value("nll", 0.0));
    std::printf("\n");
  } else {
    std::printf("\nmap: not scored\n");
  }
  const json p = s.value("prediction", json::object());
  std::printf("\n%-34s %8s %8s %8s %7s\n", "prediction", "minADE", "minFDE", "MR", "count");
  for (const char* k :
       {"with_map_uncertainty", "offline_with_map_uncertainty", "without_map_uncertainty"}) {
    if (!p.contains(k) || !p[k].is_object() || !p[k].contains("minADE")) {
      std::printf("%-34s %8s\n", k, "-");
      continue;
    }
    const json& r = p[k];
    std::printf("%-34s %8.3f %8.3f %8.3f %7lld\n", k, r.value("minADE", 0.0),
                r.value("minFDE", 0.0), r.value("MR", 0.0),
                static_cast<long long>(r.value("count", 0)));
  }
  if (p.contains("change_pct"))
    std::printf("%-34s %7.1f%% %7.1f%% %7.1f%%\n", "with vs without (offline)",
                p["change_pct"].value("minADE", 0.0), p["change_pct"].value("minFDE", 0.0),
                p["change_pct"].value("MR", 0.0));
}

int RunRun(int argc, char** argv) {
  Args args(argc, argv,
            {"drive", "version", "out", "rate", "domain-id", "config-dir", "bin-dir", "scene",
             "startup-timeout-s", "stop-timeout-s", "max-duration-s"},
            {"lockstep", "no-figures", "no-ablation"});
  if (args.Help()) {
    std::printf("%s", kHelp);
    return 0;
  }
  RunOptions o = ParseOptions(args);
  dds::InstallShutdownHandlers();
  EnsureDrive(o);
  fs::create_directories(o.out + "/logs");
  const std::string bag_path = o.out + "/recording.db3";
  std::fprintf(stderr, "mapunc run: drive %s (%s), domain %d, %s, results in %s\n", o.drive.c_str(),
               o.version.c_str(), o.domain_id,
               o.lockstep ? "lockstep" : ("rate " + Fmt("%g", o.rate)).c_str(), o.out.c_str());

  LiveOutcome live = RunLive(o, bag_path);
  const Recorded rec = ReadRecording(bag_path, live.cameras);

  json s;
  s["drive"] = o.drive;
  s["version"] = o.version;
  s["domain_id"] = o.domain_id;
  s["replay"] = o.lockstep ? json("lockstep") : json(o.rate);
  s["wall_s"] = live.wall_s;
  s["interrupted"] = live.interrupted;
  if (live.failed) s["failure"] = live.failure;
  s["recording"] = bag_path;
  for (const auto& p : live.processes)
    s["processes"][p.name] = {
        {"status", p.status.Describe()}, {"clean", p.Clean()}, {"killed", p.killed}};

  // Rates: the services' topics at their registered rate (scaled by --rate),
  // cameras at the drive's recorded rate.
  const double speed = o.lockstep || o.rate == 0.0 ? 0.0 : o.rate;
  const auto camera_rates = RecordedCameraRates(o);
  std::map<std::string, uint64_t> dropped;
  for (const auto& st : live.recorder_stats)
    dropped[st.topic] = st.dropped_queue_full + st.write_failures + st.samples_lost;
  for (int c = 0; c < kNumCameras && c < static_cast<int>(live.camera_stats.size()); ++c)
    dropped[dds::CameraImageTopic(kCameraChannels[c])] =
        live.camera_stats[c].dropped_queue_full + live.camera_stats[c].samples_lost;
  s["rates"] = json::object();
  for (const auto& [topic, arrivals] : rec.arrivals) {
    double nominal = dds::FindTopic(topic).nominal_rate_hz;
    if (auto it = camera_rates.find(topic); it != camera_rates.end()) nominal = it->second;
    const pipeline::RateStats r = pipeline::ComputeRate(arrivals, nominal * speed);
    s["rates"][topic] = {{"nominal_hz", r.nominal_hz},
                         {"achieved_hz", r.achieved_hz},
                         {"messages", r.messages},
                         {"producers", r.producers},
                         {"lost", r.lost},
                         {"late", r.late},
                         {"dropped", dropped[topic]},
                         {"duration_s", r.duration_s}};
  }

  const pipeline::LatencyResult e2e = pipeline::EndToEndLatency(rec.latency);
  s["latency_ms"]["end_to_end"] = DistributionJson(pipeline::Summarize(e2e.end_to_end_ms));
  s["latency_ms"]["end_to_end"]["predictions_without_map"] = e2e.without_map;
  s["latency_ms"]["end_to_end"]["untraced"] = e2e.untraced;
  // Where the time goes: images -> map published (camera spread, set assembly,
  // mapping), map published -> prediction received (waiting for the next
  // tracks, predicting, delivery).
  s["latency_ms"]["end_to_end"]["camera_to_map"] =
      DistributionJson(pipeline::Summarize(e2e.camera_to_map_ms));
  s["latency_ms"]["end_to_end"]["map_to_prediction"] =
      DistributionJson(pipeline::Summarize(e2e.map_to_prediction_ms));
  s["latency_ms"]["end_to_end"]["camera_spread"] =
      DistributionJson(pipeline::Summarize(e2e.camera_spread_ms));
  // Processing time per cycle, from the services' health (each message
  // reports its window's p50/p99): the median of the p50s and the 99th
  // percentile of the p99s, the start-up windows apart (SummarizeHealthLatency).
  for (const char* svc : {"mapper", "predictor", "bridge"}) {
    json d = {{"p50", nullptr}, {"p99", nullptr}, {"health_messages", 0}};
    for (const auto& [name, reports] : rec.health_latency)
      if (name.find(svc) != std::string::npos && !reports.empty()) {
        const pipeline::HealthLatencySummary h = pipeline::SummarizeHealthLatency(reports);
        d["p50"] = h.p50_ms;
        d["p99"] = h.p99_ms;
        if (std::isfinite(h.startup_p99_ms)) d["startup_p99"] = h.startup_p99_ms;
        if (h.p99_from_startup_only) d["p99_from_startup_only"] = true;
        d["health_messages"] = h.messages;
        d["service"] = name;
      }
    s["latency_ms"][svc] = d;
  }
  for (const auto& [svc, states] : rec.health_states) {
    s["health"][svc]["states"] = states;
    if (auto it = rec.health_last_error.find(svc); it != rec.health_last_error.end())
      s["health"][svc]["last_error"] = it->second;
  }
  s["bridge"] = LoadJson(o.out + "/bridge_summary.json");

  // map.* and prediction.* appear only when they were scored (a failed
  // evaluation leaves map_error / prediction_error instead).
  // Nothing to score when the services never ran (a start-up failure).
  const bool scorable =
      !live.interrupted && !(live.failed && rec.requests.empty() && rec.latency.map_inputs.empty());
  if (scorable) {
    std::fprintf(stderr, "mapunc run: scoring the maps and predictions\n");
    const int64_t score_start = MonoNowNs();
    ToolRun eval_map(o, "eval map",
                     {"eval", "map", "--drive", o.drive, "--version", o.version, "--maps", bag_path,
                      "--json", o.out + "/eval_map.json"},
                     o.out + "/logs/eval_map.log");
    auto eval_live = StartEvalPrediction(o, bag_path, "live");
    json p = json::object();
    p["method"] =
        "with_map_uncertainty: the live mapunc-predictor (use_map_uncertainty from its config); "
        "without_map_uncertainty / offline_with_map_uncertainty: the predictor service's engine "
        "replayed offline on the recording, fed the map and tracks each live prediction named, "
        "with use_map_uncertainty false / true and every other option from the same config";
    if (o.ablation) {
      try {
        json a = Ablation(o, bag_path, rec);
        p["without_map_uncertainty"] = a["without_map_uncertainty"];
        p["offline_with_map_uncertainty"] = a["offline_with_map_uncertainty"];
        for (const char* k : {"minADE", "minFDE", "MR"})
          p["change_pct"][k] =
              PctChange(a["offline_with_map_uncertainty"], a["without_map_uncertainty"], k);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "mapunc run: ablation failed: %s\n", e.what());
        p["ablation_error"] = e.what();
      }
    }
    p["with_map_uncertainty"] = FinishEvalPrediction(o, *eval_live, "live");
    if (eval_map.Finish())
      s["map"] = LoadJson(o.out + "/eval_map.json");
    else
      s["map_error"] = "mapunc eval map failed; see " + o.out + "/logs/eval_map.log";
    std::fprintf(stderr, "mapunc run: scored in %.1f s\n", (MonoNowNs() - score_start) / 1e9);
    for (const char* k : {"minADE", "minFDE", "MR", "count"})
      if (p["with_map_uncertainty"].is_object() && p["with_map_uncertainty"].contains(k))
        p[k] = p["with_map_uncertainty"][k];
    if (p["with_map_uncertainty"].is_object())
      s["prediction"] = p;
    else
      s["prediction_error"] = "mapunc eval prediction failed; see " + o.out + "/logs";
    if (o.figures) {
      std::fprintf(stderr, "mapunc run: drawing figures\n");
      try {
        pipeline::FigureInputs fi;
        fi.dataroot = o.drive;
        fi.version = o.version;
        fi.out_dir = o.out + "/figures";
        BagReader bag(bag_path);
        fi.maps = dds::ReadMaps(bag);
        fi.predictions = dds::ReadPredictions(bag);
        const std::string ablation_bag = o.out + "/predictions_without_map_uncertainty.db3";
        if (fs::exists(ablation_bag)) {
          BagReader ab(ablation_bag);
          fi.predictions_without_uncertainty = dds::ReadPredictions(ab);
        }
        const std::string with_bag = o.out + "/predictions_offline_with_map_uncertainty.db3";
        if (fs::exists(with_bag)) {
          BagReader wb(with_bag);
          fi.predictions_with_uncertainty = dds::ReadPredictions(wb);
        }
        const int64_t figures_start = MonoNowNs();
        s["figures"] = pipeline::DrawRunFigures(fi);
        std::fprintf(stderr, "mapunc run: figures in %.1f s\n",
                     (MonoNowNs() - figures_start) / 1e9);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "mapunc run: figures failed: %s\n", e.what());
        s["figures_error"] = e.what();
      }
    }
  }

  {
    std::ofstream f(o.out + "/summary.json");
    f << s.dump(2) << "\n";
  }
  PrintTable(s);
  std::printf("\nsummary: %s/summary.json   recording: %s\n", o.out.c_str(), bag_path.c_str());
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

RegisterCommand reg("run", "the whole pipeline over DDS on a drive: record, score, draw", RunRun);

}  // namespace
}  // namespace mapunc::tools
