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
  EXPECT_EQ(o.mode_selection, ModeSelection::kCoverage);
  EXPECT_GT(o.yaw_trend_s, 0.0);
  EXPECT_GT(o.driver_offset_b_m, 0.0);
  EXPECT_GT(o.yaw_rate_persistence, 0.0);
  EXPECT_LT(o.yaw_rate_persistence, 1.0);
}

// The shipped config with `from` replaced by `to` must fail to parse with a message that
// names `key` and quotes `value`.
void ExpectRejected(const std::string& from, const std::string& to, const std::string& key,
                    const std::string& value) {
  std::string t = ShippedConfig();
  t.replace(t.find(from), from.size(), to);
  ConfigReader cfg = ConfigReader::FromString(t, "p.yaml");
  try {
    ParsePredictorOptions(cfg.Child("predictor"));
    ADD_FAILURE() << "accepted: " << to;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(value), std::string::npos) << e.what();
  }
}

TEST(PredictorOptions, MissingUnknownAndOutOfRangeKeysStop) {
  std::string text = ShippedConfig();
  ExpectRejected("num_modes: 6", "num_modes: 60", "predictor.num_modes", "60");
  ExpectRejected("yaw_trend_s: 0.25", "yaw_trend_s: -1", "predictor.kinematics.yaw_trend_s", "-1");
  ExpectRejected("yaw_rate_persistence: 0.6", "yaw_rate_persistence: 2",
                 "predictor.kinematics.yaw_rate_persistence", "2");
  ExpectRejected("driver_offset_b_m: 0.235", "driver_offset_b_m: 9",
                 "predictor.scoring.driver_offset_b_m", "9");
  ExpectRejected("lane_end_spread_per_m: 0.3", "lane_end_spread_per_m: -0.3",
                 "predictor.scoring.lane_end_spread_per_m", "-0.3");
  ExpectRejected("    selection: coverage", "    selection: densest", "predictor.modes.selection",
                 "densest");
  {
    std::string t = text;
    t.replace(t.find("    nms_radius_m: 2.0\n"), 22, "");
    ConfigReader cfg = ConfigReader::FromString(t, "p.yaml");
    EXPECT_THROW(ParsePredictorOptions(cfg.Child("predictor")), ConfigError);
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
