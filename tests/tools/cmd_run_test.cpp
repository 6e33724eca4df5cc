// `mapunc run`: its options refused in-process before anything starts; then
// end to end on a short generated drive: the three services start as
// processes, exchange data over DDS, stop cleanly; the recording holds what
// the bridge sent through the pipeline; the summary has every key; SIGINT in
// the middle leaves no process behind and a usable partial recording.
#include <dirent.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "common/args.hpp"
#include "dds/bag_io.hpp"
#include "dds/topic_registry.hpp"
#include "recording/bag.hpp"
#include "tests/tools/service_processes.hpp"
#include "tools/command_registry.hpp"

namespace mapunc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::kMapunc;
using testing::MissingService;
using testing::ProcessesWith;
using testing::Shell;

int RunInProcess(std::vector<std::string> args) { return testing::CommandInProcess("run", args); }

TEST(RunCommandOptions, HelpNamesEveryOptionAndStartsNothing) {
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(RunInProcess({"--help"}), 0);
  const std::string help = ::testing::internal::GetCapturedStdout();
  for (const char* flag : {"--drive", "--version", "--out", "--rate", "--lockstep", "--domain-id",
                           "--config-dir", "--bin-dir", "--scene", "--startup-timeout-s",
                           "--stop-timeout-s", "--max-duration-s", "--no-figures", "--no-ablation"})
    EXPECT_NE(help.find(flag), std::string::npos) << flag;
}

TEST(RunCommandOptions, RefusesRateTogetherWithLockstep) {
  EXPECT_THROW(RunInProcess({"--drive", "/nonexistent", "--rate", "2", "--lockstep"}), ArgError);
}

TEST(RunCommandOptions, RefusesANegativeRateAndADomainOutsideTheDdsRange) {
  EXPECT_THROW(RunInProcess({"--drive", "/nonexistent", "--rate", "-1"}), ArgError);
  EXPECT_THROW(RunInProcess({"--drive", "/nonexistent", "--domain-id", "233"}), ArgError);
  EXPECT_THROW(RunInProcess({"--drive", "/nonexistent", "--domain-id", "-1"}), ArgError);
}

TEST(RunCommandOptions, RequiresADrive) { EXPECT_THROW(RunInProcess({"--rate", "1"}), ArgError); }

class MapuncRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = ::testing::TempDir() + "/mapunc_run_test_" + std::to_string(::getpid());
    fs::create_directories(root_);
    drive_ = root_ + "/drive";
    if (!MissingService().empty()) return;
    drive_ok_ = Shell(kMapunc + " synth --out " + drive_ +
                      " --seed 7 --scenes 1 --duration-s 6 > " + root_ + "/synth.log 2>&1") == 0;
  }
  // A failed run keeps its logs and run directory for diagnosis (the message names them).
  static void TearDownTestSuite() {
    if (::testing::UnitTest::GetInstance()->Failed())
      std::fprintf(stderr, "kept for diagnosis: %s\n", root_.c_str());
    else
      fs::remove_all(root_);
  }
  void SetUp() override {
    const std::string missing = MissingService();
    ASSERT_TRUE(missing.empty()) << MAPUNC_BIN_DIR << "/" << missing << " is not built";
    ASSERT_TRUE(drive_ok_) << "mapunc synth failed; see " << root_ << "/synth.log";
  }
  static std::string root_, drive_;
  static bool drive_ok_;
};
std::string MapuncRunTest::root_, MapuncRunTest::drive_;
bool MapuncRunTest::drive_ok_ = false;

json LoadJson(const std::string& path) {
  std::ifstream f(path);
  return json::parse(f);
}

TEST_F(MapuncRunTest, WholePipelineRunsRecordsScoresAndStopsCleanly) {
  const std::string out = root_ + "/run";
  const int rc = Shell(kMapunc + " run --drive " + drive_ + " --out " + out +
                       " --domain-id 55 --rate 1 > " + root_ + "/run.log 2>&1");
  EXPECT_EQ(rc, 0) << "see " << root_ << "/run.log";
  EXPECT_TRUE(ProcessesWith("--domain-id 55").empty()) << ProcessesWith("--domain-id 55")[0];

  const json s = LoadJson(out + "/summary.json");
  for (const char* svc : {"bridge", "mapper", "predictor"}) {
    ASSERT_TRUE(s["processes"].contains(svc)) << svc;
    EXPECT_TRUE(s["processes"][svc]["clean"].get<bool>()) << svc << ": " << s["processes"][svc];
  }
  // Every key the summary promises.
  for (const char* topic : {"mapunc/map", "mapunc/predictions", "mapunc/health", "mapunc/tracks",
                            "mapunc/ego_state", "mapunc/camera/CAM_FRONT/image"}) {
    ASSERT_TRUE(s["rates"].contains(topic)) << topic;
    EXPECT_TRUE(s["rates"][topic]["nominal_hz"].is_number()) << topic;
    EXPECT_TRUE(s["rates"][topic]["achieved_hz"].is_number()) << topic;
    EXPECT_GT(s["rates"][topic]["achieved_hz"].get<double>(), 0.0) << topic;
  }
  for (const char* k : {"end_to_end", "mapper", "predictor"}) {
    EXPECT_TRUE(s["latency_ms"][k]["p50"].is_number()) << k << ": " << s["latency_ms"][k];
    EXPECT_TRUE(s["latency_ms"][k]["p99"].is_number()) << k << ": " << s["latency_ms"][k];
  }
  EXPECT_GT(s["latency_ms"]["end_to_end"]["p50"].get<double>(), 0.0);
  ASSERT_TRUE(s.contains("map")) << s.value("map_error", std::string());
  ASSERT_TRUE(s.contains("prediction")) << s.value("prediction_error", std::string());
  EXPECT_TRUE(s["map"]["mAP"].is_number()) << s["map"];
  for (const char* figure : {"map_gt_vs_online", "prediction_modes", "animation"})
    EXPECT_TRUE(s["figures"].contains(figure)) << figure << ": " << s["figures"];
  // The report as a browser shows it: every figure and the animation's frame load in headless
  // Chromium (the script fails on a missing or undecodable image).
  ASSERT_TRUE(fs::exists(out + "/index.html"));
  EXPECT_EQ(
      Shell(std::string("python3 ") + MAPUNC_SOURCE_DIR + "/tests/run/html_report_in_browser.py " +
            out + "/index.html > " + root_ + "/browser.log 2>&1"),
      0)
      << "see " << root_ << "/browser.log";
  EXPECT_TRUE(s["map"]["calibration"]["coverage_90"].is_number()) << s["map"];
  for (const char* row : {"with_map_uncertainty", "without_map_uncertainty"})
    for (const char* k : {"minADE", "minFDE", "MR"})
      EXPECT_TRUE(s["prediction"][row][k].is_number())
          << row << "." << k << ": " << s["prediction"];

  // The recording holds what went through: maps and predictions without
  // sequence gaps (reliable topics), tracks and ego state as the bridge sent them.

  BagReader bag(out + "/recording.db3");
  const json bridge = LoadJson(out + "/bridge_summary.json");
  // Tracks and ego state are reliable with depth 1 (issue contract): on a
  // loaded machine a new sample can overtake the repair of the previous one
  // at the recorder, so at most a couple may be superseded, never more.
  for (const char* topic : {dds::kTracksTopic, dds::kEgoStateTopic}) {
    const int64_t sent = bridge["messages"][topic].get<int64_t>();
    EXPECT_LE(bag.Count(topic), sent) << topic;
    EXPECT_GE(bag.Count(topic) + 2, sent) << topic;
  }
  EXPECT_GT(bag.Count(dds::kMapTopic), 0);
  EXPECT_GT(bag.Count(dds::kPredictionsTopic), 0);
  EXPECT_GE(bag.Count(dds::kHealthTopic), 3);
  EXPECT_EQ(s["rates"]["mapunc/map"]["messages"].get<int64_t>(), bag.Count(dds::kMapTopic));
  EXPECT_EQ(s["rates"]["mapunc/map"]["lost"].get<int64_t>(), 0);
  EXPECT_EQ(s["rates"]["mapunc/predictions"]["lost"].get<int64_t>(), 0);
  int64_t bad = -1;
  const auto maps = dds::ReadSamples<msg::ProbVectorMap>(bag, dds::kMapTopic, &bad);
  EXPECT_EQ(bad, 0);
  for (const auto& m : maps) EXPECT_FALSE(m.header().input_stamps_ns().empty());
}

// The whole job secured: `mapunc security init` makes the identities, every
// service runs under its own, the recorder under the read-only observer, and
// maps and predictions flow with nothing lost.
TEST_F(MapuncRunTest, SecuredRunUsesTheIdentitiesSecurityInitMade) {
  const std::string sec = root_ + "/security", out = root_ + "/run-secured";
  ASSERT_EQ(Shell(kMapunc + " security init --out " + sec + " > " + root_ + "/sec.log 2>&1"), 0)
      << "see " << root_ << "/sec.log";
  const int rc = Shell(kMapunc + " run --drive " + drive_ + " --out " + out + " --security " + sec +
                       " --domain-id 57 --rate 1 --no-figures --no-ablation > " + root_ +
                       "/run-secured.log 2>&1");
  EXPECT_EQ(rc, 0) << "see " << root_ << "/run-secured.log";
  EXPECT_TRUE(ProcessesWith("--domain-id 57").empty());
  const json s = LoadJson(out + "/summary.json");
  for (const char* topic :
       {"mapunc/map", "mapunc/predictions", "mapunc/tracks", "mapunc/camera/CAM_FRONT/image"}) {
    ASSERT_TRUE(s["rates"].contains(topic)) << topic;
    EXPECT_GT(s["rates"][topic]["messages"].get<int64_t>(), 0) << topic;
  }
  EXPECT_EQ(s["rates"]["mapunc/map"]["lost"].get<int64_t>(), 0);
  EXPECT_EQ(s["rates"]["mapunc/predictions"]["lost"].get<int64_t>(), 0);
  // That anything was recorded shows both ends were secured: the secure
  // governance refuses unauthenticated participants, so a plain service and
  // the secured recorder (or the reverse) would never have matched.
}

TEST_F(MapuncRunTest, InterruptLeavesNoProcessAndAUsablePartialRecording) {
  const std::string out = root_ + "/interrupted";
  const std::string bag_path = out + "/recording.db3";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string log = root_ + "/interrupted.log";
    freopen(log.c_str(), "w", stdout);
    freopen(log.c_str(), "a", stderr);
    ::execl(kMapunc.c_str(), kMapunc.c_str(), "run", "--drive", drive_.c_str(), "--out",
            out.c_str(), "--domain-id", "56", "--rate", "1", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Interrupt once maps are being recorded (generous timeout for a busy machine).
  int64_t maps = 0;
  for (int i = 0; i < 1200 && maps < 5; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!fs::exists(bag_path)) continue;
    try {
      BagReader peek(bag_path);
      maps = peek.Count(dds::kMapTopic);
    } catch (const std::exception&) {
    }
  }
  EXPECT_GE(maps, 5) << "no maps recorded within 120 s; see " << root_ << "/interrupted.log";
  ::kill(pid, SIGINT);
  int status = 0;
  pid_t done = 0;
  for (int i = 0; i < 1200 && done == 0; ++i) {
    done = ::waitpid(pid, &status, WNOHANG);
    if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (done == 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    FAIL() << "mapunc run did not end within 120 s of SIGINT";
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_TRUE(ProcessesWith("--domain-id 56").empty()) << ProcessesWith("--domain-id 56")[0];

  BagReader bag(bag_path);
  EXPECT_GE(bag.Count(dds::kMapTopic), maps);
  int64_t bad = -1;
  EXPECT_FALSE(dds::ReadSamples<msg::ProbVectorMap>(bag, dds::kMapTopic, &bad).empty());
  EXPECT_EQ(bad, 0);
  const json s = LoadJson(out + "/summary.json");
  EXPECT_TRUE(s["interrupted"].get<bool>());
  EXPECT_TRUE(s["rates"]["mapunc/map"]["achieved_hz"].is_number());
}

}  // namespace
}  // namespace mapunc
