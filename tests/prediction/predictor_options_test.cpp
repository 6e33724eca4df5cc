#include "prediction/predictor_options.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace mapunc::prediction {
namespace {

std::string ShippedConfig() {
  std::ifstream f(std::string(MAPUNC_SOURCE_DIR) + "/configs/predictor.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(PredictorOptions, ParsesTheShippedConfig) {
  ConfigReader cfg = ConfigReader::FromString(ShippedConfig(), "predictor.yaml");
  const PredictorOptions o = ParsePredictorOptions(cfg.Child("predictor"));
  EXPECT_EQ(o.history_steps, 20);
  EXPECT_EQ(o.future_steps, 30);
  EXPECT_EQ(o.num_modes, 6);
  EXPECT_TRUE(o.use_map_uncertainty);
  EXPECT_EQ(o.mode_selection, ModeSelection::kGreedy);
}

TEST(PredictorOptions, MissingUnknownAndOutOfRangeKeysStop) {
  std::string text = ShippedConfig();
  {
    std::string t = text;
    t.replace(t.find("num_modes: 6"), 12, "num_modes: 60");
    ConfigReader cfg = ConfigReader::FromString(t, "p.yaml");
    try {
      ParsePredictorOptions(cfg.Child("predictor"));
      FAIL() << "out of range accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("predictor.num_modes"), std::string::npos);
    }
  }
  {
    std::string t = text;
    t.replace(t.find("    nms_radius_m: 2.0\n"), 22, "");
    ConfigReader cfg = ConfigReader::FromString(t, "p.yaml");
    EXPECT_THROW(ParsePredictorOptions(cfg.Child("predictor")), ConfigError);
  }
  {
    std::string t = text;
    const std::string key = "    selection: greedy";
    t.replace(t.find(key), key.size(), "    selection: densest");
    ConfigReader cfg = ConfigReader::FromString(t, "p.yaml");
    try {
      ParsePredictorOptions(cfg.Child("predictor"));
      FAIL() << "unknown mode selection accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("predictor.modes.selection"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("densest"), std::string::npos) << e.what();
    }
  }
  {
    std::string t = text;
    t.replace(t.find("  num_modes: 6\n"), 15, "  num_modes: 6\n  nmodes: 6\n");
    ConfigReader cfg = ConfigReader::FromString(t, "p.yaml");
    ConfigReader p = cfg.Child("predictor");
    ParsePredictorOptions(p);
    EXPECT_THROW(p.Finish(), ConfigError);
  }
}

}  // namespace
}  // namespace mapunc::prediction
