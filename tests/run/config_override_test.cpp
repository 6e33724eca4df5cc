// The configs a run writes for its services: the shipped file with exactly
// one value changed, still accepted by the service's strict config reader.
#include "run/config_override.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bridge/bridge_options.hpp"
#include "common/config_reader.hpp"
#include "predictor_service/service_options.hpp"

namespace mapunc::run {
namespace {

namespace fs = std::filesystem;

const std::string kShippedConfigs = std::string(MAPUNC_SOURCE_DIR) + "/configs";

class ConfigOverride : public ::testing::Test {
 protected:
  ConfigOverride() {
    fs::create_directories(out_);
    o_.config_dir = kShippedConfigs;
    o_.out = out_;
  }
  ~ConfigOverride() override { fs::remove_all(out_); }
  // The shipped file with section.key set to value, as YAML text.
  static std::string ShippedWith(const std::string& svc, const std::string& section,
                                 const std::string& key, double value) {
    YAML::Node n = YAML::LoadFile(kShippedConfigs + "/" + svc + ".yaml");
    n[section][key] = value;
    return YAML::Dump(n);
  }
  const std::string out_ =
      ::testing::TempDir() + "/mapunc-config-override-" + std::to_string(::getpid());
  RunOptions o_;
};

TEST_F(ConfigOverride, ChangesOnlyTheNamedKeyAndSaysSoInItsFirstLine) {
  const std::string dir = out_ + "/configs";
  fs::create_directories(dir);
  std::ofstream(dir + "/svc.yaml") << "a:\n  x: 1.5\n  y: keep\nb:\n  z: [1, 2]\n";
  const std::string path = WriteConfigOverride(dir, out_, "svc", "a", "x", 4.0);
  EXPECT_EQ(path, out_ + "/svc.yaml");
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "# configs/svc.yaml as mapunc run uses it (a.x: 4)");
  const YAML::Node n = YAML::LoadFile(path);
  EXPECT_DOUBLE_EQ(n["a"]["x"].as<double>(), 4.0);
  EXPECT_EQ(n["a"]["y"].as<std::string>(), "keep");
  EXPECT_EQ(n["b"]["z"][1].as<int>(), 2);
  // The source stays as it is.
  EXPECT_DOUBLE_EQ(YAML::LoadFile(dir + "/svc.yaml")["a"]["x"].as<double>(), 1.5);
}

TEST_F(ConfigOverride, RunBridgeConfigWaitsForSubscribersAndIsOtherwiseTheShippedOne) {
  const std::string path = WriteRunBridgeConfig(o_);
  EXPECT_EQ(YAML::Dump(YAML::LoadFile(path)),
            ShippedWith("bridge", "bridge", "wait_for_subscribers_s", 10.0));
  ConfigReader reader = ConfigReader::FromFile(path);
  const bridge::BridgeOptions b = bridge::ParseBridgeOptions(reader);
  EXPECT_DOUBLE_EQ(b.wait_for_subscribers_s, 10.0);
}

TEST_F(ConfigOverride, LockstepPredictorConfigDoesNotWaitForAMapAndIsOtherwiseTheShippedOne) {
  const std::string path = WriteLockstepPredictorConfig(o_);
  EXPECT_EQ(YAML::Dump(YAML::LoadFile(path)),
            ShippedWith("predictor", "service", "map_wait_ms", 0.0));
  const auto c = predictor_service::LoadPredictorServiceConfig(path);
  EXPECT_DOUBLE_EQ(c.service.map_wait_ms, 0.0);
}

}  // namespace
}  // namespace mapunc::run
