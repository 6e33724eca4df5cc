// The systemd units pass `systemd-analyze verify` with no warning about them,
// and say what deploy/ promises: notify + watchdog, restart on failure,
// resource limits, the shared environment file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::vector<std::string> kServices = {"bridge", "mapper", "predictor"};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size())
    s.replace(pos, from.size(), to);
  return s;
}

std::string RunCommand(const std::string& cmd, int* status) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) {
    *status = -1;
    return out;
  }
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  *status = ::pclose(p);
  return out;
}

bool HaveSystemdAnalyze() {
  int status = 0;
  RunCommand("command -v systemd-analyze", &status);
  return status == 0;
}

// The units with their install paths pointed at a scratch prefix. ExecStart
// must name an executable: the built service when present, else a stand-in.
class SystemdUnitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/mapunc_units_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    for (const char* sub : {"/bin", "/etc", "/units"}) ::mkdir((dir_ + sub).c_str(), 0755);
    for (const auto& svc : kServices) {
      const std::string real = std::string(MAPUNC_BIN_DIR) + "/mapunc-" + svc;
      const std::string exe = dir_ + "/bin/mapunc-" + svc;
      if (::access(real.c_str(), X_OK) == 0) {
        ASSERT_EQ(::symlink(real.c_str(), exe.c_str()), 0);
      } else {
        WriteFile(exe, "#!/bin/sh\nexit 0\n");
        ::chmod(exe.c_str(), 0755);
      }
    }
    for (const std::string name : {"mapunc-bridge.service", "mapunc-mapper.service",
                                   "mapunc-predictor.service", "mapunc.target"}) {
      std::string text =
          ReadFile(std::string(MAPUNC_SOURCE_DIR) + "/deploy/systemd/" + name + ".in");
      ASSERT_FALSE(text.empty()) << name;
      text = ReplaceAll(text, "@MAPUNC_BIN_DIR@", dir_ + "/bin");
      text = ReplaceAll(text, "@MAPUNC_CONF_DIR@", dir_ + "/etc");
      text = ReplaceAll(text, "@MAPUNC_DATA_DIR@", dir_);
      text = ReplaceAll(text, "@MAPUNC_DOC_DIR@", dir_);
      EXPECT_EQ(text.find('@'), std::string::npos) << name << " has an unsubstituted variable";
      WriteFile(dir_ + "/units/" + name, text);
      units_.push_back(dir_ + "/units/" + name);
    }
  }
  void TearDown() override { RunCommand("rm -rf '" + dir_ + "'", &ignored_); }

  std::string dir_;
  std::vector<std::string> units_;
  int ignored_ = 0;
};

TEST_F(SystemdUnitsTest, PassSystemdAnalyzeVerify) {
  ASSERT_TRUE(HaveSystemdAnalyze())
      << "systemd-analyze is not installed (scripts/ensure_deps installs `systemd`)";
  std::string cmd = "systemd-analyze verify --man=no";
  for (const auto& u : units_) cmd += " '" + u + "'";
  int status = 0;
  const std::string out = RunCommand(cmd, &status);
  EXPECT_EQ(status, 0) << out;
  // Unknown keys and bad values are only warnings; none may name our units.
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(line.find(dir_), std::string::npos) << line;
}

TEST_F(SystemdUnitsTest, VerifyCatchesABrokenUnit) {
  ASSERT_TRUE(HaveSystemdAnalyze())
      << "systemd-analyze is not installed (scripts/ensure_deps installs `systemd`)";
  // The check above can fail: a unit whose program is missing is rejected.
  std::string text = ReadFile(units_[0]);
  text = ReplaceAll(text, dir_ + "/bin/mapunc-bridge", dir_ + "/bin/absent");
  WriteFile(units_[0], text);
  int status = 0;
  const std::string out =
      RunCommand("systemd-analyze verify --man=no '" + units_[0] + "'", &status);
  EXPECT_NE(status, 0) << out;
}

TEST_F(SystemdUnitsTest, ServicesAreSupervisedAndLimited) {
  for (size_t i = 0; i < kServices.size(); ++i) {
    const std::string text = ReadFile(units_[i]);
    for (const char* key : {"Type=notify", "WatchdogSec=", "Restart=on-failure", "CPUQuota=",
                            "MemoryMax=", "EnvironmentFile=", "--domain-id ${MAPUNC_DOMAIN_ID}",
                            "--dds-profiles ${MAPUNC_DDS_PROFILES}"})
      EXPECT_NE(text.find(key), std::string::npos) << kServices[i] << " lacks " << key;
  }
}

TEST(DeployEnvTest, EnvironmentFileNamesDomainAndProfile) {
  const std::string text = ReadFile(std::string(MAPUNC_SOURCE_DIR) + "/deploy/env/mapunc.env.in");
  for (const char* key : {"MAPUNC_DOMAIN_ID=", "MAPUNC_DDS_PROFILES=",
                          "MAPUNC_DDS_PARTICIPANT_PROFILE=", "MAPUNC_DATAROOT="})
    EXPECT_NE(text.find(key), std::string::npos) << key;
}

TEST(LaunchScriptTest, ParsesAndAnswersHelp) {
  const std::string script = std::string(MAPUNC_SOURCE_DIR) + "/deploy/launch.sh";
  int status = 0;
  std::string out = RunCommand("bash -n '" + script + "'", &status);
  EXPECT_EQ(status, 0) << out;
  out = RunCommand("'" + script + "' --help", &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("--domain-id"), std::string::npos) << out;
  out = RunCommand("'" + script + "' --no-such-flag", &status);
  EXPECT_NE(status, 0) << out;
}

}  // namespace
