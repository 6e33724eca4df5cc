// The three services as processes on a generated drive, with `mapunc record`
// (the observer) capturing every topic, plain or secured, on one host or
// across network namespaces (each process may run under a command prefix such
// as `ip netns exec NS`). The recording gives per-topic counts, sequence
// gaps, rates and write-to-receive latencies, and the pipeline latency from
// the bridge's tracks message to the prediction answering it.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "dds/bag_io.hpp"
#include "dds/topic_registry.hpp"
#include "recording/bag.hpp"
#include "run/child_process.hpp"

namespace mapunc::deploy::testing {

namespace fs = std::filesystem;

inline const std::string kBin = MAPUNC_BIN_DIR;
inline const std::string kSource = MAPUNC_SOURCE_DIR;

/// A 12 s `mapunc synth` drive (seed 11) in a fresh scratch directory named after the test
/// (`name`), the drive the pipeline tests play; `ok` false when synth failed (see
/// root/synth.log). The directory (the drive and every run's recording, ~450 MB) is removed
/// when the test passes; kept, and named, when it fails or MAPUNC_KEEP_TEST_FILES is set.
struct GeneratedDrive {
  std::string root;
  std::string drive;
  bool ok = false;
  explicit GeneratedDrive(const std::string& name)
      : root(::testing::TempDir() + "/mapunc_" + name + "_" + std::to_string(::getpid())),
        drive(root + "/drive") {
    fs::remove_all(root);
    fs::create_directories(root);
    ok = std::system((kBin + "/mapunc synth --out " + drive +
                      " --seed 11 --scenes 1 --duration-s 12 > " + root + "/synth.log 2>&1")
                         .c_str()) == 0;
  }
  GeneratedDrive(const GeneratedDrive&) = delete;
  GeneratedDrive& operator=(const GeneratedDrive&) = delete;
  ~GeneratedDrive() {
    if (::testing::Test::HasFailure() || std::getenv("MAPUNC_KEEP_TEST_FILES")) {
      std::cerr << "kept for a look: " << root << "\n";
      return;
    }
    std::error_code ignored;  // a failed clean-up must not fail the test
    fs::remove_all(root, ignored);
  }
};

/// A further reader of the pipeline (e.g. another DDS vendor's), started with
/// the recorder and stopped the same way (SIGINT once the bridge is done and
/// the last outputs are out); its output goes to <dir>/<name>.log.
struct ExtraObserver {
  std::string name;
  std::vector<std::string> argv;
  std::vector<std::string> env;  // "NAME=value"
};

struct PipelineSetup {
  std::string dir;    // scratch directory (logs, configs, the recording)
  std::string drive;  // a `mapunc synth` drive
  int domain = 0;
  std::string security_dir;       // "" = plain
  std::string bridge_profiles;    // profiles file of the bridge's side
  std::string consumer_profiles;  // of the mapper, predictor and recorder
  std::string participant_profile = "mapunc_localhost";
  std::vector<std::string> bridge_prefix, consumer_prefix;  // e.g. ip netns exec NS
  double settle_s = 10.0;  // consumers and recorder up (and authenticated) before the bridge
  std::string naming;      // --dds-naming for every process ("": the configs', native)
  std::vector<ExtraObserver> observers;
};

struct TopicFigures {
  int64_t published = -1;  // by the bridge (its summary); -1: not a bridge topic
  int64_t received = 0;    // in the recording
  int64_t seq_gaps = 0;    // missing sequence numbers between received samples, per producer
  int64_t first_seq = 0;   // lowest sequence number received (1: from the first sample on)
  double rate_hz = 0;      // receive rate over the recording
  double latency_p50_ms = 0, latency_p99_ms = 0;  // publish_time -> recorder's receive time
};

struct PipelineResult {
  std::map<std::string, TopicFigures> topics;
  size_t predictions = 0, predictions_with_map = 0;
  double e2e_p50_ms = 0, e2e_p99_ms = 0;  // tracks published -> its prediction received
  size_t e2e_samples = 0;
  std::string bridge_exit, failure;
};

inline double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> Cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Per-topic figures of samples of type T in the recording.
template <class T>
void Measure(const BagReader& bag, const std::string& topic, TopicFigures* f,
             std::map<int64_t, int64_t>* publish_by_stamp = nullptr) {
  std::map<std::string, std::vector<uint32_t>> seqs;
  std::vector<double> lat;
  int64_t first = 0, last = 0;
  dds::ForEachSample<T>(bag, topic, [&](const T& s, const BagMessage& m) {
    auto& h = const_cast<T&>(s).header();
    seqs[h.producer().to_string()].push_back(h.seq());
    lat.push_back(static_cast<double>(m.receive_time_ns - h.publish_time_ns()) * 1e-6);
    if (publish_by_stamp) (*publish_by_stamp)[h.stamp_ns()] = h.publish_time_ns();
    if (first == 0) first = m.receive_time_ns;
    last = m.receive_time_ns;
    ++f->received;
  });
  for (auto& [producer, v] : seqs) {
    std::sort(v.begin(), v.end());
    if (!v.empty() && (f->first_seq == 0 || v.front() < f->first_seq)) f->first_seq = v.front();
    for (size_t i = 1; i < v.size(); ++i)
      if (v[i] > v[i - 1] + 1) f->seq_gaps += v[i] - v[i - 1] - 1;
  }
  if (f->received >= 2 && last > first) f->rate_hz = (f->received - 1) * 1e9 / (last - first);
  f->latency_p50_ms = Percentile(lat, 0.50);
  f->latency_p99_ms = Percentile(lat, 0.99);
}

inline std::vector<std::string> DdsFlags(const PipelineSetup& s, const std::string& profiles) {
  std::vector<std::string> f = {"--domain-id", std::to_string(s.domain),    "--dds-profiles",
                                profiles,      "--dds-participant-profile", s.participant_profile};
  if (!s.security_dir.empty()) f.insert(f.end(), {"--security", s.security_dir});
  if (!s.naming.empty()) f.insert(f.end(), {"--dds-naming", s.naming});
  return f;
}

/// Runs the pipeline over the whole drive once (real time) and reads the recording.
inline PipelineResult RunPipeline(const PipelineSetup& s) {
  PipelineResult r;
  fs::create_directories(s.dir);
  // The shipped bridge config, waiting for the mapper (and recorder) on every camera.
  std::string bridge_cfg = Slurp(kSource + "/configs/bridge.yaml");
  const std::string from = "wait_for_subscribers_s: 0.0", to = "wait_for_subscribers_s: 30.0";
  bridge_cfg.replace(bridge_cfg.find(from), from.size(), to);
  const std::string progress = "progress: auto ";
  bridge_cfg.replace(bridge_cfg.find(progress), progress.size(), "progress: log  ");
  std::ofstream(s.dir + "/bridge.yaml") << bridge_cfg;
  const std::string bag = s.dir + "/observer.db3";
  fs::remove(bag);
  const auto consumer = DdsFlags(s, s.consumer_profiles);
  using run::ChildProcess;
  auto recorder = std::make_unique<ChildProcess>(
      "record",
      Cat(s.consumer_prefix,
          Cat({kBin + "/mapunc", "record", "--topics", "all", "--out", bag}, consumer)),
      s.dir + "/record.log");
  std::vector<std::unique_ptr<ChildProcess>> observers;
  for (const auto& o : s.observers)
    observers.push_back(
        std::make_unique<ChildProcess>(o.name, o.argv, s.dir + "/" + o.name + ".log", o.env));
  auto predictor = std::make_unique<ChildProcess>(
      "predictor",
      Cat(s.consumer_prefix,
          Cat({kBin + "/mapunc-predictor", "--config", kSource + "/configs/predictor.yaml"},
              consumer)),
      s.dir + "/predictor.log");
  auto mapper = std::make_unique<ChildProcess>(
      "mapper",
      Cat(s.consumer_prefix,
          Cat({kBin + "/mapunc-mapper", "--config", kSource + "/configs/mapper.yaml"}, consumer)),
      s.dir + "/mapper.log");
  std::this_thread::sleep_for(std::chrono::duration<double>(s.settle_s));
  const std::string summary = s.dir + "/bridge_summary.json";
  ChildProcess bridge(
      "bridge",
      Cat(s.bridge_prefix, Cat({kBin + "/mapunc-bridge", "--config", s.dir + "/bridge.yaml",
                                "--dataroot", s.drive, "--summary-json", summary},
                               DdsFlags(s, s.bridge_profiles))),
      s.dir + "/bridge.log");
  const auto bridge_status = bridge.WaitFor(std::chrono::seconds(300));
  r.bridge_exit = bridge_status ? bridge_status->Describe() : "still running after 300 s";
  // The last map and prediction, and the observer draining what it queued.
  std::this_thread::sleep_for(std::chrono::seconds(5));
  mapper->Stop();
  predictor->Stop();
  recorder->Signal(SIGINT);
  for (auto& o : observers) o->Signal(SIGINT);
  recorder->WaitFor(std::chrono::seconds(20));
  recorder->Stop();
  for (auto& o : observers) o->Stop();
  if (!bridge_status || !bridge_status->Success()) {
    r.failure = "bridge: " + r.bridge_exit + "; log " + s.dir + "/bridge.log:\n" +
                Slurp(s.dir + "/bridge.log");
    return r;
  }
  const nlohmann::json sum = nlohmann::json::parse(Slurp(summary));
  BagReader reader(bag);
  for (const auto& t : dds::AllTopics()) {
    TopicFigures& f = r.topics[t.name];
    if (sum["messages"].contains(t.name)) f.published = sum["messages"][t.name].get<int64_t>();
  }
  std::map<int64_t, int64_t> tracks_published;
  for (const auto& t : dds::AllTopics()) {
    TopicFigures& f = r.topics[t.name];
    if (t.type_name == "mapunc::msg::CameraImage") Measure<msg::CameraImage>(reader, t.name, &f);
  }
  Measure<msg::CameraRig>(reader, dds::kCameraRigTopic, &r.topics[dds::kCameraRigTopic]);
  Measure<msg::EgoState>(reader, dds::kEgoStateTopic, &r.topics[dds::kEgoStateTopic]);
  Measure<msg::TrackedObjects>(reader, dds::kTracksTopic, &r.topics[dds::kTracksTopic],
                               &tracks_published);
  Measure<msg::ProbVectorMap>(reader, dds::kMapTopic, &r.topics[dds::kMapTopic]);
  Measure<msg::PredictedTrajectories>(reader, dds::kPredictionsTopic,
                                      &r.topics[dds::kPredictionsTopic]);
  Measure<msg::ServiceHealth>(reader, dds::kHealthTopic, &r.topics[dds::kHealthTopic]);
  std::vector<double> e2e;
  dds::ForEachSample<msg::PredictedTrajectories>(
      reader, dds::kPredictionsTopic,
      [&](const msg::PredictedTrajectories& p, const BagMessage& m) {
        ++r.predictions;
        r.predictions_with_map += p.map_used();
        auto& h = const_cast<msg::PredictedTrajectories&>(p).header();
        if (h.input_stamps_ns().size() < 2) return;
        auto it = tracks_published.find(h.input_stamps_ns()[1]);
        if (it != tracks_published.end())
          e2e.push_back(static_cast<double>(m.receive_time_ns - it->second) * 1e-6);
      });
  r.e2e_samples = e2e.size();
  r.e2e_p50_ms = Percentile(e2e, 0.50);
  r.e2e_p99_ms = Percentile(e2e, 0.99);
  return r;
}

/// The figures as a table on stdout (docs/deploy.md quotes them).
inline void PrintFigures(const std::string& title, const PipelineResult& r) {
  std::printf("\n%s\n%-34s %9s %9s %5s %8s %9s %9s\n", title.c_str(), "topic", "published",
              "received", "gaps", "rate_hz", "p50_ms", "p99_ms");
  for (const auto& [name, f] : r.topics)
    std::printf("%-34s %9lld %9lld %5lld %8.2f %9.2f %9.2f\n", name.c_str(),
                static_cast<long long>(f.published), static_cast<long long>(f.received),
                static_cast<long long>(f.seq_gaps), f.rate_hz, f.latency_p50_ms, f.latency_p99_ms);
  std::printf(
      "predictions %zu (with map %zu); tracks -> prediction latency p50 %.1f ms, p99 %.1f "
      "ms (%zu samples)\n",
      r.predictions, r.predictions_with_map, r.e2e_p50_ms, r.e2e_p99_ms, r.e2e_samples);
  std::fflush(stdout);
}

/// What every run must show: the bridge finished, every registered topic
/// arrived, every bridge sample from the first one the observer got (within
/// the first second: matching) to the end reached it, no sequence gap, and
/// predictions that used the mapper's maps.
inline void ExpectEverythingDelivered(const PipelineResult& r) {
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  for (const auto& [name, f] : r.topics) {
    EXPECT_GT(f.received, 0) << name;
    if (f.published >= 0) {
      EXPECT_LE(f.first_seq, 12) << name << ": the observer matched late";
      EXPECT_EQ(f.received, f.published - f.first_seq + 1) << name << ": lost on the way";
    }
    EXPECT_EQ(f.seq_gaps, 0) << name;
  }
  EXPECT_GT(r.predictions_with_map, r.predictions / 2);
  EXPECT_GT(r.e2e_samples, 0u);
}

}  // namespace mapunc::deploy::testing
