#include "run/soak_supervisor.hpp"

#include <signal.h>

#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>

#include "bridge/fault_control.hpp"
#include "common/time.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"
#include "run/child_process.hpp"
#include "run/format_double.hpp"
#include "run/proc_sampler.hpp"
#include "run/service_launch.hpp"
#include "run/soak_observer.hpp"
#include "run/soak_schedule.hpp"

namespace mapunc::run {
namespace {

constexpr const char* kWho = "mapunc soak";

// One service and its current process.
struct Service {
  std::unique_ptr<ChildProcess> proc;
  int incarnation = 0;
  bool down = false;     // killed by a fault, waiting for its restart
  bool stopped = false;  // SIGSTOPped by a fault
  uint64_t last_ticks = 0;
  double last_sample_s = -1;
};

class Soak {
 public:
  Soak(const SoakOptions& o, const FaultPlan& plan, SoakRecord* rec)
      : o_(o),
        plan_(plan),
        rec_(rec),
        observer_(o.run, rec),
        control_path_(o.run.out + "/bridge_faults.yaml") {
    for (const auto& f : plan.faults)
      rec->faults.push_back({FaultKindName(f.kind), f.target, {}, {}});
    for (const char* s : {"bridge", "mapper", "predictor"}) rec->restarts[s] = 0;
  }

  void StartUp() {
    const int64_t t0 = MonoNowNs();
    Start("predictor");
    Start("mapper");
    WaitUntilMapperAndPredictorAreUp(
        o_.run, t0, observer_, {services_["predictor"].proc.get(), services_["mapper"].proc.get()});
    if (!bridge::WriteBridgeFaults(control_path_, bridge::NoBridgeFaults()))
      throw std::runtime_error("cannot write " + control_path_);
  }

  void Run(const std::function<void(const SoakRecord&)>& checkpoint) {
    if (dds::ShutdownRequested()) return;
    t0_ = MonoNowNs();
    observer_.Begin(t0_);
    Start("bridge");
    const std::vector<SoakAction> actions = ScheduleOf(plan_);
    size_t next = 0;
    double next_sample = 0, next_progress = o_.progress_period_s, next_checkpoint = 60;
    while (!dds::ShutdownRequested()) {
      observer_.Poll(std::chrono::milliseconds(20));
      const double t = Now();
      if (t >= o_.duration_s) break;
      while (next < actions.size() && actions[next].t_s <= t) Do(actions[next++], t);
      CatchCrashes(t);
      if (t >= next_sample) next_sample += 1.0, SampleProcesses(t);
      if (t >= next_progress) next_progress += o_.progress_period_s, Progress(t);
      if (t >= next_checkpoint && checkpoint) {
        next_checkpoint += 60;
        rec_->duration_s = t;
        rec_->violations = observer_.violations();
        checkpoint(*rec_);
      }
    }
    rec_->duration_s = Now();
  }

  void StopAll() {
    if (t0_ > 0 && rec_->duration_s == 0) rec_->duration_s = Now();
    for (auto& [name, s] : services_)
      if (s.proc && !s.down) {
        if (s.stopped) s.proc->Signal(SIGCONT);  // a stopped process cannot act on SIGTERM
        s.proc->Signal(SIGTERM);
      }
    for (auto& [name, s] : services_) {
      if (!s.proc || s.down) continue;
      bool killed = false;
      const ExitStatus st = s.proc->Stop(
          std::chrono::milliseconds(static_cast<int64_t>(o_.run.stop_timeout_s * 1000)), &killed);
      std::fprintf(stderr, "%s: mapunc-%s %s%s\n", kWho, name.c_str(), st.Describe().c_str(),
                   killed ? " (SIGKILL after timeout)" : "");
    }
    observer_.Poll(std::chrono::milliseconds(0));
    for (const auto& [topic, n] : observer_.violations())
      std::fprintf(stderr, "%s: %llu samples on %s broke the contract\n", kWho,
                   static_cast<unsigned long long>(n), topic.c_str());
  }

  const std::map<std::string, uint64_t>& violations() const { return observer_.violations(); }

 private:
  double Now() const { return (MonoNowNs() - t0_) / 1e9; }

  void Start(const std::string& svc) {
    std::vector<std::string> extra;
    if (svc == "bridge") {
      extra = BridgeReplayArgs(o_.run);
      extra.insert(extra.end(), {"--loop", "--fault-control", control_path_});
    }
    Service& s = services_[svc];
    if (s.proc) ++s.incarnation;
    s.proc = StartService(o_.run, svc, extra, kWho);
    s.down = s.stopped = false;
    s.last_sample_s = -1;
  }

  void Do(const SoakAction& a, double t) {
    FaultRecord& f = rec_->faults[a.fault];
    if (a.begins) f.at_s = t;
    if (a.ends) f.ends_s = t;
    std::fprintf(stderr, "%s: %7.1f s  fault %s %s %s\n", kWho, t, f.kind.c_str(), f.target.c_str(),
                 a.begins ? "begins" : "ends");
    Service* s = services_.count(a.service) ? &services_[a.service] : nullptr;
    switch (a.type) {
      case SoakAction::kKill:
        if (s && s->proc && !s->down) {
          s->proc->Signal(SIGKILL);
          (void)s->proc->WaitFor(std::chrono::seconds(5));
          s->down = true;
        }
        break;
      case SoakAction::kStart:
        Start(a.service);
        ++rec_->restarts[a.service];
        break;
      case SoakAction::kStop:
        if (s && s->proc && !s->down) s->proc->Signal(SIGSTOP), s->stopped = true;
        break;
      case SoakAction::kContinue:
        if (s && s->proc && s->stopped) s->proc->Signal(SIGCONT), s->stopped = false;
        break;
      case SoakAction::kBridgeFaults:
        if (!bridge::WriteBridgeFaults(control_path_, a.faults))
          std::fprintf(stderr, "%s: cannot write %s\n", kWho, control_path_.c_str());
        break;
    }
  }

  // A service that ended without being told to is a crash; it is restarted
  // at once, as systemd's Restart=always would.
  void CatchCrashes(double t) {
    for (auto& [name, s] : services_) {
      if (!s.proc || s.down || s.proc->Running()) continue;
      ++rec_->crashes;
      std::fprintf(stderr, "%s: %7.1f s  CRASH: mapunc-%s %s; restarting it (see %s/logs/%s.log)\n",
                   kWho, t, name.c_str(), s.proc->status()->Describe().c_str(), o_.run.out.c_str(),
                   name.c_str());
      Start(name);
      ++rec_->restarts[name];
    }
  }

  void SampleProcesses(double t) {
    for (auto& [name, s] : services_) {
      if (!s.proc || s.down) continue;
      const auto u = ReadProcUsage(s.proc->pid());
      if (!u) continue;
      ProcessSample p;
      p.t_s = t;
      p.incarnation = s.incarnation;
      p.rss_mb = u->rss_mb;
      p.cpu_pct =
          s.last_sample_s < 0 ? 0.0 : CpuPercent(s.last_ticks, u->cpu_ticks, t - s.last_sample_s);
      p.threads = u->threads;
      p.open_files = u->open_files;
      if (s.last_sample_s >= 0) rec_->processes[name].push_back(p);  // the first has no CPU share
      s.last_ticks = u->cpu_ticks;
      s.last_sample_s = t;
    }
  }

  void Progress(double t) {
    auto count = [this](const char* topic) { return rec_->topics[topic].events.size(); };
    uint64_t lost = 0, map_used = 0;
    for (const auto& [topic, series] : rec_->topics)
      for (const auto& e : series.events) lost += series.reliable ? e.lost : 0;
    for (const auto& p : rec_->predictions) map_used += p.map_used;
    std::string line = std::string(kWho) + ": " + FormatDouble("%6.0f", t) + "/" +
                       FormatDouble("%.0f", o_.duration_s) + " s  maps " +
                       std::to_string(count(dds::kMapTopic)) + "  predictions " +
                       std::to_string(count(dds::kPredictionsTopic)) + " (map-based " +
                       std::to_string(map_used) + ")  lost " + std::to_string(lost) + "  crashes " +
                       std::to_string(rec_->crashes) + "  |";
    for (const auto& [svc, state] : observer_.health()) line += " " + svc + " " + state;
    line += "  | RSS";
    for (const auto& [svc, samples] : rec_->processes)
      if (!samples.empty())
        line += " " + svc + " " + FormatDouble("%.0f", samples.back().rss_mb) + " MB";
    std::fprintf(stderr, "%s\n", line.c_str());
  }

  const SoakOptions& o_;
  const FaultPlan& plan_;
  SoakRecord* rec_;
  SoakObserver observer_;
  const std::string control_path_;
  std::map<std::string, Service> services_;
  int64_t t0_ = 0;
};

}  // namespace

bool SuperviseSoak(const SoakOptions& o, const FaultPlan& plan, SoakRecord* record,
                   std::string* error, const std::function<void(const SoakRecord&)>& checkpoint) {
  bool ok = true;
  Soak soak(o, plan, record);
  try {
    soak.StartUp();
    soak.Run(checkpoint);
  } catch (const std::exception& e) {
    ok = false;
    *error = e.what();
  }
  if (dds::ShutdownRequested())
    std::fprintf(stderr, "%s: interrupted: stopping every process\n", kWho);
  soak.StopAll();
  record->violations = soak.violations();
  return ok;
}

}  // namespace mapunc::run
