#include "mapping/mapper_options.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace mapunc::mapping {
namespace {

std::string ShippedConfig() {
  std::ifstream f(std::string(MAPUNC_SOURCE_DIR) + "/configs/mapper.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(MapperOptions, ShippedConfigParsesCompletely) {
  ConfigReader cfg = ConfigReader::FromString(ShippedConfig(), "configs/mapper.yaml");
  ConfigReader m = cfg.Child("mapper");
  const MapperOptions o = ParseMapperOptions(m);
  EXPECT_NO_THROW(m.Finish());
  EXPECT_EQ(o.backend, "geometric");
  EXPECT_EQ(o.num_vertices, 20);
  EXPECT_DOUBLE_EQ(o.range_x_m, 60.0);
  EXPECT_DOUBLE_EQ(o.range_y_m, 30.0);
}

TEST(MapperOptions, MissingOrOutOfRangeKeysNameTheirPath) {
  std::string text = ShippedConfig();
  std::string missing = text;
  missing.replace(missing.find("    cell_size_m: 0.15"),
                  std::string("    cell_size_m: 0.15").size(), "");
  try {
    ConfigReader cfg = ConfigReader::FromString(missing, "mapper.yaml");
    ParseMapperOptions(cfg.Child("mapper"));
    FAIL() << "no error for a missing key";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mapper.bev.cell_size_m"), std::string::npos) << e.what();
  }
  std::string bad = text;
  bad.replace(bad.find("decode_reduction: 2"), std::string("decode_reduction: 2").size(),
              "decode_reduction: 3");
  ConfigReader cfg = ConfigReader::FromString(bad, "mapper.yaml");
  EXPECT_THROW(ParseMapperOptions(cfg.Child("mapper")), ConfigError);
  // A tilt window too short ever to hold half its length of 10 Hz poses is refused by name
  // (0 turns the tilt off and stays allowed).
  for (const char* window : {"pose_tilt_window_s: 0.2", "pose_tilt_window_s: 0.0"}) {
    std::string t = text;
    t.replace(t.find("pose_tilt_window_s: 2.0"), std::string("pose_tilt_window_s: 2.0").size(),
              window);
    ConfigReader c = ConfigReader::FromString(t, "mapper.yaml");
    try {
      ParseMapperOptions(c.Child("mapper"));
      EXPECT_EQ(std::string(window), "pose_tilt_window_s: 0.0") << "accepted " << window;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(window), "pose_tilt_window_s: 0.2") << e.what();
      EXPECT_NE(std::string(e.what()).find("mapper.bev.pose_tilt_window_s"), std::string::npos)
          << e.what();
    }
  }
  std::string unknown = text;
  unknown.replace(unknown.find("  streaming:"), 12, "  stremaing_typo: 1\n  streaming:");
  ConfigReader cfg2 = ConfigReader::FromString(unknown, "mapper.yaml");
  ConfigReader m2 = cfg2.Child("mapper");
  ParseMapperOptions(m2);
  EXPECT_THROW(m2.Finish(), ConfigError);
}

}  // namespace
}  // namespace mapunc::mapping
