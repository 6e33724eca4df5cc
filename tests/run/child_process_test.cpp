#include "run/child_process.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace mapunc::run {
namespace {

std::string ReadFile(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool Alive(pid_t pid) { return ::kill(pid, 0) == 0; }

TEST(ChildProcessTest, RunsWithLogAndEnvironmentAndReportsExitCode) {
  const std::string log = ::testing::TempDir() + "/child_" + std::to_string(::getpid()) + ".log";
  std::remove(log.c_str());
  ChildProcess c("echo", {"/bin/sh", "-c", "echo out $MAPUNC_TEST_VALUE; echo err >&2; exit 3"},
                 log, {"MAPUNC_TEST_VALUE=42"});
  const auto s = c.WaitFor(std::chrono::seconds(20));
  ASSERT_TRUE(s.has_value());
  EXPECT_TRUE(s->exited);
  EXPECT_EQ(s->code, 3);
  EXPECT_FALSE(s->Success());
  EXPECT_EQ(ReadFile(log), "out 42\nerr\n");
  std::remove(log.c_str());
}

TEST(ChildProcessTest, StopEndsAPoliteProcessWithSigterm) {
  ChildProcess c("sleeper", {"/bin/sleep", "60"}, "");
  EXPECT_TRUE(c.Running());
  bool killed = true;
  const ExitStatus s = c.Stop(std::chrono::seconds(10), &killed);
  EXPECT_FALSE(killed);
  EXPECT_FALSE(s.exited);
  EXPECT_EQ(s.signal, SIGTERM);
  EXPECT_FALSE(Alive(c.pid()));
}

TEST(ChildProcessTest, StopKillsAProcessThatIgnoresSigterm) {
  ChildProcess c("stubborn", {"/bin/sh", "-c", "trap '' TERM; while :; do sleep 0.05; done"}, "");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the trap be installed
  bool killed = false;
  const ExitStatus s = c.Stop(std::chrono::milliseconds(300), &killed);
  EXPECT_TRUE(killed);
  EXPECT_EQ(s.signal, SIGKILL);
  EXPECT_FALSE(Alive(c.pid()));
}

TEST(ChildProcessTest, MissingProgramIsReportedWithItsPath) {
  try {
    ChildProcess c("ghost", {"/nonexistent/mapunc-ghost"}, "");
    FAIL() << "started a missing program";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mapunc-ghost"), std::string::npos);
  }
}

}  // namespace
}  // namespace mapunc::run
