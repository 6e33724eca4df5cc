// `mapunc soak`: its options refused in-process before anything starts; then
// a 40 s soak on a short generated drive with a small plan (the mapper
// killed and restarted, a camera dropped): the JSON has the keys with
// sane values, the CSV a row, the plots exist, nothing is left running; and
// Ctrl-C in the middle still writes the results and leaves no process.
// DDS domains 120, 121.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "common/args.hpp"
#include "common/config_reader.hpp"
#include "tests/tools/service_processes.hpp"

namespace mapunc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

int SoakInProcess(const std::vector<std::string>& args) {
  return testing::CommandInProcess("soak", args);
}

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

TEST(SoakCommandOptions, HelpNamesEveryOptionAndStartsNothing) {
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(SoakInProcess({"--help"}), 0);
  const std::string help = ::testing::internal::GetCapturedStdout();
  for (const char* flag : {"--drive", "--duration", "--faults", "--rate", "--out", "--domain-id",
                           "--progress-s", "3600s", "60m", "1h"})
    EXPECT_NE(help.find(flag), std::string::npos) << flag;
}

TEST(SoakCommandOptions, RefusesABadDurationAMissingOutAndAPlanThatDoesNotFit) {
  const std::string out = ::testing::TempDir() + "/soak-opts";
  EXPECT_THROW(SoakInProcess({"--drive", "/nonexistent", "--duration", "10d", "--out", out}),
               ArgError);
  EXPECT_THROW(SoakInProcess({"--drive", "/nonexistent", "--duration", "1h"}), ArgError);
  EXPECT_THROW(SoakInProcess({"--duration", "1h", "--out", out}), ArgError);
  // The default plan is written for 5 minutes: 20 s cannot hold it.
  try {
    SoakInProcess({"--drive", "/nonexistent", "--duration", "20s", "--out", out});
    FAIL() << "a plan that cannot fit in 20 s was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("soak_faults.yaml"), std::string::npos) << e.what();
  }
  const std::string plan = ::testing::TempDir() + "/bad-plan.yaml";
  std::ofstream(plan) << "span_s: 40\nfaults:\n  - {kind: kill, target: mapper, at_s: 5}\n";
  EXPECT_THROW(SoakInProcess({"--drive", "/nonexistent", "--duration", "40s", "--faults", plan,
                              "--out", out}),
               ConfigError);
  EXPECT_FALSE(fs::exists(out + "/logs"));  // refused before anything started
}

class MapuncSoakTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = ::testing::TempDir() + "/mapunc_soak_test_" + std::to_string(::getpid());
    fs::create_directories(root_);
    drive_ = root_ + "/drive";
    plan_ = root_ + "/plan.yaml";
    // The mapper stays down 3 s: longer than the predictor's map timeout plus one health
    // period, so its DEGRADED report is certain (after a 1 s outage a quick restart can
    // bring maps back before the predictor notices: nothing to detect).
    std::ofstream(plan_) << "span_s: 40\nfaults:\n"
                            "  - {kind: kill, target: mapper, at_s: 12, restart_after_s: 3}\n"
                            "  - {kind: drop_camera, target: CAM_FRONT, at_s: 24, duration_s: 3}\n";
    if (!testing::MissingService().empty()) return;
    drive_ok_ =
        testing::Shell(testing::kMapunc + " synth --out " + drive_ +
                       " --seed 7 --scenes 1 --duration-s 6 > " + root_ + "/synth.log 2>&1") == 0;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  void SetUp() override {
    const std::string missing = testing::MissingService();
    ASSERT_TRUE(missing.empty()) << MAPUNC_BIN_DIR << "/" << missing << " is not built";
    ASSERT_TRUE(drive_ok_) << "mapunc synth failed; see " << root_ << "/synth.log";
  }
  static std::string root_, drive_, plan_;
  static bool drive_ok_;
};
std::string MapuncSoakTest::root_, MapuncSoakTest::drive_, MapuncSoakTest::plan_;
bool MapuncSoakTest::drive_ok_ = false;

TEST_F(MapuncSoakTest, ASoakWithAKillAndADroppedCameraWritesSaneFigures) {
  const std::string out = root_ + "/soak";
  const int rc = testing::Shell(testing::kMapunc + " soak --drive " + drive_ + " --duration 40s" +
                                " --faults " + plan_ + " --out " + out +
                                " --domain-id 120 --progress-s 5 > " + root_ + "/soak.log 2>&1");
  ASSERT_TRUE(WIFEXITED(rc)) << Slurp(root_ + "/soak.log");
  EXPECT_TRUE(testing::ProcessesWith("--domain-id 120").empty())
      << testing::ProcessesWith("--domain-id 120")[0];
  const std::string log = Slurp(root_ + "/soak.log");
  ASSERT_TRUE(fs::exists(out + "/soak.json")) << log;
  const json j = json::parse(Slurp(out + "/soak.json"));
  // ok may be true or false on a loaded machine (recovery within 2 s is a
  // figure, not a test); the exit code agrees with it.
  EXPECT_EQ(WEXITSTATUS(rc), j["ok"].get<bool>() ? 0 : 1) << log;

  EXPECT_GE(j["duration_s"].get<double>(), 40.0);
  EXPECT_EQ(j["crashes"], 0) << log;
  EXPECT_EQ(j["restarts"]["mapper"], 1);
  EXPECT_EQ(j["restarts"]["predictor"], 0);
  EXPECT_EQ(j["restarts"]["bridge"], 0);
  for (const char* t : {"mapunc/map", "mapunc/predictions", "mapunc/tracks", "mapunc/health"}) {
    EXPECT_TRUE(j["lost"].contains(t)) << t;
    EXPECT_TRUE(j["lost_in_faults"].contains(t)) << t;
    EXPECT_GT(j["rate_hz"][t]["p50"].get<double>(), 0.0) << t;
  }
  EXPECT_FALSE(j["lost"].contains("mapunc/camera/CAM_FRONT/image"));  // best effort
  // The 6 s drive looped: the tracks kept coming for the whole 40 s (at rate 1, 10 Hz).
  EXPECT_GT(j["rate_hz"]["mapunc/tracks"]["p50"].get<double>() * 40, 6 * 10 * 3);
  EXPECT_NE(Slurp(out + "/logs/bridge.log").find("looping"), std::string::npos);
  const auto& lat = j["latency_ms"]["end_to_end"];
  EXPECT_GT(lat["p50"].get<double>(), 0.0);
  EXPECT_LE(lat["p50"].get<double>(), lat["p99"].get<double>());
  EXPECT_LE(lat["p99"].get<double>(), lat["max"].get<double>());
  for (const char* s : {"bridge", "mapper", "predictor"}) {
    EXPECT_GT(j["rss_mb"][s]["start"].get<double>(), 1.0) << s;
    EXPECT_GE(j["rss_mb"][s]["max"].get<double>(), j["rss_mb"][s]["end"].get<double>()) << s;
    EXPECT_GT(j["cpu_pct"][s]["p50"].get<double>(), 0.0) << s;
    EXPECT_TRUE(j["rss_growth_mb_per_h"].contains(s)) << s;  // null: no sample after a minute
  }
  ASSERT_EQ(j["faults"].size(), 2u);
  const json& kill = j["faults"][0];
  EXPECT_EQ(kill["kind"], "kill");
  EXPECT_EQ(kill["target"], "mapper");
  EXPECT_GE(kill["at_s"].get<double>(), 12.0);
  EXPECT_GE(kill["ends_s"].get<double>(), 15.0);  // the plan's times: never early
  EXPECT_GT(kill["ends_s"].get<double>(), kill["at_s"].get<double>());
  ASSERT_FALSE(kill["recovered_s"].is_null()) << log;  // maps came back after the restart
  EXPECT_GE(kill["recovered_s"].get<double>(), kill["ends_s"].get<double>());
  ASSERT_FALSE(kill["detected_s"].is_null()) << log;  // the predictor noticed the missing map
  EXPECT_GE(kill["detected_s"].get<double>(), kill["at_s"].get<double>());
  const json& drop = j["faults"][1];
  EXPECT_EQ(drop["kind"], "drop_camera");
  EXPECT_EQ(drop["target"], "CAM_FRONT");
  EXPECT_GE(drop["at_s"].get<double>(), 24.0);
  EXPECT_GE(drop["ends_s"].get<double>(), 27.0);
  // The camera really stopped: CAM_FRONT ran below the other cameras.
  EXPECT_LT(j["rate_hz"]["mapunc/camera/CAM_FRONT/image"]["p50"].get<double>(),
            j["rate_hz"]["mapunc/camera/CAM_BACK/image"]["p50"].get<double>());

  std::istringstream csv(Slurp(out + "/soak.csv"));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(row.rfind("0,0,", 0), 0u) << row;
  EXPECT_NE(row.find("\"kill:mapper;drop_camera:CAM_FRONT\""), std::string::npos) << row;
  for (const char* png : {"rss.png", "latency.png", "rates.png"})
    EXPECT_GT(fs::file_size(out + "/" + png), 1000u) << png;
}

TEST_F(MapuncSoakTest, InterruptWritesTheResultsSoFarAndLeavesNoProcess) {
  const std::string out = root_ + "/interrupted";
  const std::string log = root_ + "/interrupted.log";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    freopen(log.c_str(), "w", stdout);
    freopen(log.c_str(), "a", stderr);
    ::execl(testing::kMapunc.c_str(), testing::kMapunc.c_str(), "soak", "--drive", drive_.c_str(),
            "--duration", "120s", "--faults", plan_.c_str(), "--out", out.c_str(), "--domain-id",
            "121", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Interrupt once the plan's first fault is over (120 s: the kill at 36 s).
  bool seen = false;
  for (int i = 0; i < 1800 && !seen; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    seen = Slurp(log).find("fault kill mapper ends") != std::string::npos;
  }
  EXPECT_TRUE(seen) << Slurp(log);
  ::kill(pid, SIGINT);
  int status = 0;
  pid_t done = 0;
  for (int i = 0; i < 1200 && done == 0; ++i) {
    done = ::waitpid(pid, &status, WNOHANG);
    if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (done == 0) ::kill(pid, SIGKILL), ::waitpid(pid, &status, 0);
  ASSERT_NE(done, 0) << "mapunc soak did not end within 120 s of SIGINT";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130) << Slurp(log);
  EXPECT_TRUE(testing::ProcessesWith("--domain-id 121").empty())
      << testing::ProcessesWith("--domain-id 121")[0];
  const json j = json::parse(Slurp(out + "/soak.json"));
  EXPECT_LT(j["duration_s"].get<double>(), 120.0);
  EXPECT_GT(j["duration_s"].get<double>(), 36.0);
  EXPECT_FALSE(j["faults"][0]["ends_s"].is_null());
  EXPECT_TRUE(j["faults"][1]["at_s"].is_null());  // not reached
  EXPECT_FALSE(j["ok"].get<bool>());              // a fault never carried out is not recovered
  EXPECT_TRUE(fs::exists(out + "/soak.csv"));
  EXPECT_TRUE(fs::exists(out + "/rates.png"));
}

}  // namespace
}  // namespace mapunc
