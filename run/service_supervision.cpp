#include "run/service_supervision.hpp"

#include <signal.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "common/time.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"
#include "run/child_process.hpp"
#include "run/format_double.hpp"
#include "run/live_recorder.hpp"
#include "run/service_launch.hpp"

namespace mapunc::run {

namespace {

// After the recorder sees the bridge's writers, before the bridge is told to start.
constexpr int64_t kBridgeSettleNs = 500'000'000;

// The service processes of one run and the recorder that watches them; one
// method per phase of the run.
class Supervisor {
 public:
  Supervisor(const RunOptions& o, const std::string& bag_path, SupervisionOutcome* out)
      : o_(o), logs_(o.out + "/logs"), live_(o, bag_path), out_(out) {}

  ChildProcess* Start(const std::string& svc, const std::vector<std::string>& extra) {
    children_.push_back(StartService(o_, svc, extra, "mapunc run"));
    return children_.back().get();
  }

  /// Ready when both services' writers are matched by the recorder; throws
  /// when one ends or the start-up timeout passes.
  void WaitUntilMapperAndPredictorAreUp(int64_t t0) {
    std::vector<ChildProcess*> services;
    for (auto& c : children_) services.push_back(c.get());
    run::WaitUntilMapperAndPredictorAreUp(o_, t0, live_, services);
  }

  /// nullptr when the run was interrupted before. The bridge holds its replay
  /// until the recorder has matched every topic it publishes, so the
  /// recording starts at the drive's first sample (see bridge/start_signal.hpp).
  ChildProcess* StartBridge() {
    if (dds::ShutdownRequested()) return nullptr;
    std::vector<std::string> args = BridgeReplayArgs(o_);
    args.push_back("--start-on-signal");
    // Writers already matched (another participant on the domain) are not this bridge's.
    const std::vector<uint64_t> before = live_.BridgeTopicsMatched();
    ChildProcess* bridge = Start("bridge", args);
    auto sees_it = [&] {
      const std::vector<uint64_t> now = live_.BridgeTopicsMatched();
      for (size_t k = 0; k < now.size(); ++k)
        if (now[k] <= before[k]) return false;
      return true;
    };
    // Loading a large drive comes first: as long as the run's start-up may take.
    const int64_t deadline = MonoNowNs() + static_cast<int64_t>(o_.startup_timeout_s * 1e9);
    while (!sees_it() && bridge->Running() && !dds::ShutdownRequested()) {
      live_.Poll(std::chrono::milliseconds(20));
      if (MonoNowNs() > deadline) {
        std::fprintf(stderr,
                     "mapunc run: the recorder has not matched every bridge topic within %.0f s; "
                     "starting the drive anyway (its first samples may be missing)\n",
                     o_.startup_timeout_s);
        break;
      }
    }
    // The recorder has seen the bridge's writers; give the writers the moment
    // it takes them to see the recorder's readers too.
    const int64_t settle_end = MonoNowNs() + kBridgeSettleNs;
    while (MonoNowNs() < settle_end && !dds::ShutdownRequested())
      live_.Poll(std::chrono::milliseconds(20));
    bridge->Signal(SIGUSR1);
    return bridge;
  }

  /// Records until the bridge ends, a service fails (out->failed), Ctrl-C or
  /// --max-duration-s; a progress line every 2 s.
  void RecordWhileTheDrivePlays(ChildProcess* bridge) {
    const int64_t play_start = MonoNowNs();
    int64_t next_progress = play_start + 2'000'000'000LL;
    while (bridge && !dds::ShutdownRequested()) {
      live_.Poll(std::chrono::milliseconds(50));
      if (!bridge->Running()) break;
      if (ChildProcess* c = FailedService()) {
        out_->failed = true;
        out_->failure = "mapunc-" + c->name() + " ended during the run (" +
                        c->status()->Describe() + "); see " + logs_ + "/" + c->name() + ".log";
        break;
      }
      const int64_t now = MonoNowNs();
      if (o_.max_duration_s > 0 && now - play_start > o_.max_duration_s * 1e9) break;
      if (now >= next_progress) {
        next_progress += 2'000'000'000LL;
        PrintProgress(now - play_start);
      }
    }
  }

  /// The last map and predictions are still on their way when the drive
  /// ends: waits until nothing new arrives for 0.5 s (at most 5 s).
  void DrainAfterTheDrive(ChildProcess* bridge) {
    if (!bridge || bridge->Running() || dds::ShutdownRequested() || out_->failed) return;
    std::fprintf(stderr, "mapunc run: drive finished (bridge %s); draining the pipeline\n",
                 bridge->status()->Describe().c_str());
    const int64_t drain_end = MonoNowNs() + 5'000'000'000LL;
    uint64_t last = 0;
    int64_t last_change = MonoNowNs();
    while (MonoNowNs() < drain_end && !dds::ShutdownRequested()) {
      live_.Poll(std::chrono::milliseconds(50));
      const uint64_t n = live_.Written(dds::kMapTopic) + live_.Written(dds::kPredictionsTopic);
      if (n != last) last = n, last_change = MonoNowNs();
      if (MonoNowNs() - last_change > 500'000'000LL) break;
    }
  }

  /// SIGTERM to every service at once, then reaps each (SIGKILL after the
  /// timeout); stores what the recorder saw and flushes the recording.
  void StopAllAndFinishRecording() {
    for (auto& c : children_) c->Signal(SIGTERM);
    for (auto& c : children_) {
      ProcessReport r;
      r.name = c->name();
      r.stopped_by_us = c->Running();
      r.status = c->Stop(std::chrono::milliseconds(static_cast<int64_t>(o_.stop_timeout_s * 1000)),
                         &r.killed);
      std::fprintf(stderr, "mapunc run: mapunc-%s %s%s\n", r.name.c_str(),
                   r.status.Describe().c_str(), r.killed ? " (SIGKILL after timeout)" : "");
      out_->processes.push_back(r);
    }
    children_.clear();
    out_->dropped = live_.Dropped();
    live_.Finish();
    out_->cameras = live_.cameras();
  }

 private:
  // A service that ended by itself (not because Ctrl-C reached the whole
  // process group, which stops the services too).
  ChildProcess* FailedService() {
    if (dds::ShutdownRequested()) return nullptr;
    for (auto& c : children_)
      if (c->name() != "bridge" && !c->Running()) return c.get();
    return nullptr;
  }

  void PrintProgress(int64_t played_ns) {
    std::string line = "mapunc run: " + FormatDouble("%6.1f", played_ns / 1e9) + " s  maps " +
                       std::to_string(live_.Written(dds::kMapTopic)) + "  predictions " +
                       std::to_string(live_.Written(dds::kPredictionsTopic)) + "  tracks " +
                       std::to_string(live_.Written(dds::kTracksTopic)) + "  images " +
                       std::to_string(live_.cameras().size());
    for (const auto& [svc, h] : live_.health())
      line += "  | " + svc + " " + h.state + " " + FormatDouble("%.1f", h.p50_ms) + " ms";
    std::fprintf(stderr, "%s\n", line.c_str());
  }

  const RunOptions& o_;
  const std::string logs_;
  LiveRecorder live_;
  SupervisionOutcome* out_;
  std::vector<std::unique_ptr<ChildProcess>> children_;
};

}  // namespace

SupervisionOutcome SuperviseServices(const RunOptions& o, const std::string& bag_path) {
  SupervisionOutcome out;
  Supervisor supervisor(o, bag_path, &out);
  const int64_t t0 = MonoNowNs();
  try {
    supervisor.Start("predictor", {});
    supervisor.Start("mapper", {});
    supervisor.WaitUntilMapperAndPredictorAreUp(t0);
    ChildProcess* bridge = supervisor.StartBridge();
    supervisor.RecordWhileTheDrivePlays(bridge);
    supervisor.DrainAfterTheDrive(bridge);
  } catch (const std::exception& e) {
    out.failed = true;
    out.failure = e.what();
  }
  out.interrupted = dds::ShutdownRequested();
  if (out.interrupted) std::fprintf(stderr, "mapunc run: interrupted: stopping every process\n");
  supervisor.StopAllAndFinishRecording();
  out.wall_s = (MonoNowNs() - t0) / 1e9;
  return out;
}

}  // namespace mapunc::run
