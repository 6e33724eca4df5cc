// How a run (and a soak) starts its services: the command line of each (the supervision
// itself runs processes and is tested end to end in tests/tools/cmd_run_test.cpp).
#include "run/service_launch.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace mapunc::run {
namespace {

namespace fs = std::filesystem;

const std::string kShippedConfigs = std::string(MAPUNC_SOURCE_DIR) + "/configs";

class ServiceLaunch : public ::testing::Test {
 protected:
  ServiceLaunch() {
    fs::create_directories(out_);
    o_.config_dir = kShippedConfigs;
    o_.out = out_;
    o_.bin_dir = "/opt/mapunc/bin";
    o_.domain_id = 171;
  }
  ~ServiceLaunch() override { fs::remove_all(out_); }
  const std::string out_ =
      ::testing::TempDir() + "/mapunc-service-launch-" + std::to_string(::getpid());
  RunOptions o_;
};

TEST_F(ServiceLaunch, ServiceArgvUsesTheRewrittenConfigsOnlyWhereTheRunNeedsThem) {
  using Argv = std::vector<std::string>;
  EXPECT_EQ(ServiceArgv(o_, "bridge"),
            (Argv{"/opt/mapunc/bin/mapunc-bridge", "--config", out_ + "/bridge.yaml", "--domain-id",
                  "171", "--dds-naming", "native"}));
  EXPECT_EQ(ServiceArgv(o_, "mapper"),
            (Argv{"/opt/mapunc/bin/mapunc-mapper", "--config", kShippedConfigs + "/mapper.yaml",
                  "--domain-id", "171", "--dds-naming", "native"}));
  EXPECT_EQ(ServiceArgv(o_, "predictor")[2], kShippedConfigs + "/predictor.yaml");
  EXPECT_FALSE(fs::exists(out_ + "/predictor.yaml"));
  o_.lockstep = true;
  EXPECT_EQ(ServiceArgv(o_, "predictor")[2], out_ + "/predictor.yaml");
  EXPECT_TRUE(fs::exists(out_ + "/predictor.yaml"));
}

TEST_F(ServiceLaunch, EveryServiceGetsTheRunsNaming) {
  o_.naming = dds::TopicNaming::kRos2;
  for (const char* svc : {"bridge", "mapper", "predictor"}) {
    const std::vector<std::string> argv = ServiceArgv(o_, svc);
    auto it = std::find(argv.begin(), argv.end(), "--dds-naming");
    ASSERT_NE(it, argv.end()) << svc;
    ASSERT_NE(it + 1, argv.end()) << svc;
    EXPECT_EQ(*(it + 1), "ros2") << svc;
  }
}

TEST_F(ServiceLaunch, TheBridgeReplaysAtTheRateOrInLockstepAndOnlyTheScenesAsked) {
  o_.drive = "/d";
  o_.version = "v1.0-x";
  o_.rate = 2.0;
  o_.scenes = {"scene-1"};
  using Argv = std::vector<std::string>;
  EXPECT_EQ(BridgeReplayArgs(o_),
            (Argv{"--dataroot", "/d", "--version", "v1.0-x", "--summary-json",
                  out_ + "/bridge_summary.json", "--rate", "2", "--scene", "scene-1"}));
  o_.lockstep = true;
  o_.scenes.clear();
  EXPECT_EQ(BridgeReplayArgs(o_).back(), "--lockstep");
}

}  // namespace
}  // namespace mapunc::run
