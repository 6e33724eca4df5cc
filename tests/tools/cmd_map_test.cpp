// `mapunc map` on a drive without a map expansion, as real drives come: a generated drive with
// its maps/expansion removed is mapped, drawn (prediction and cameras), and refused by the
// evaluation with the location named, as a user would run the commands.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "dds/bag_io.hpp"
#include "recording/bag.hpp"
#include "tests/support/read_text.hpp"

namespace mapunc {
namespace {

namespace fs = std::filesystem;

using mapunc::testing::ReadText;

const std::string kMapunc = std::string(MAPUNC_BIN_DIR) + "/mapunc ";

// A fresh directory for one test, named for it and this process.
fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// `mapunc synth` of a one-scene, 2 s drive into dir/drive, with `flags` added; its exit status.
int SynthDrive(const fs::path& dir, const std::string& flags = "") {
  return std::system((kMapunc + "synth --out " + (dir / "drive").string() +
                      " --seed 3 --scenes 1 --duration-s 2 " + flags + " > " +
                      (dir / "synth.log").string() + " 2>&1")
                         .c_str());
}

TEST(MapCommand, MapsADriveWithoutMapExpansionAndVizAndEvalSayWhatTheyCannotDo) {
  const fs::path dir = FreshDir("mapunc-map-cmd");
  const std::string& bin = kMapunc;
  const std::string drive = (dir / "drive").string();
  ASSERT_EQ(SynthDrive(dir), 0);
  fs::remove_all(fs::path(drive) / "maps" / "expansion");

  const std::string maps = (dir / "maps.db3").string();
  const std::string map_cmd = bin + "map --drive " + drive + " --out " + maps + " --config " +
                              MAPUNC_SOURCE_DIR + "/configs/mapper.yaml > " +
                              (dir / "map.log").string() + " 2>&1";
  ASSERT_EQ(std::system(map_cmd.c_str()), 0) << ReadText(dir / "map.log");
  {
    BagReader bag(maps);
    int64_t n = 0;
    dds::ForEachSample<msg::ProbVectorMap>(
        bag, dds::kMapTopic, [&](const msg::ProbVectorMap&, const BagMessage&) { ++n; });
    EXPECT_GT(n, 10);  // 10 Hz over the scene's 1.5 s of keyframes
  }

  const std::string viz_cmd = bin + "viz map --drive " + drive + " --maps " + maps + " --out " +
                              (dir / "fig").string() + " --frames 2 --cameras > " +
                              (dir / "viz.log").string() + " 2>&1";
  EXPECT_EQ(std::system(viz_cmd.c_str()), 0) << ReadText(dir / "viz.log");
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir / "fig")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 2);
  EXPECT_NE(ReadText(dir / "viz.log").find("no map expansion for location synth-city"),
            std::string::npos);

  const std::string eval_cmd = bin + "eval map --drive " + drive + " --maps " + maps + " --json " +
                               (dir / "eval.json").string() + " > " + (dir / "eval.log").string() +
                               " 2>&1";
  EXPECT_NE(std::system(eval_cmd.c_str()), 0);
  EXPECT_NE(
      ReadText(dir / "eval.log").find("no map expansion for location synth-city: nothing to score"),
      std::string::npos)
      << ReadText(dir / "eval.log");
  EXPECT_FALSE(fs::exists(dir / "eval.json"));
  if (!std::getenv("MAPUNC_KEEP_TEST_FILES")) fs::remove_all(dir);
}

// The body rotation the mapper finds, per map, for comparing with the drive's
// recorded pitch and roll (docs/mapper.md, "Body motion").
TEST(MapCommand, WritesTheBodyRotationFoundForEveryMapWhenRegistrationIsOn) {
  const fs::path dir = FreshDir("mapunc-map-body");
  const std::string& bin = kMapunc;
  const std::string drive = (dir / "drive").string();
  ASSERT_EQ(SynthDrive(dir, "--body-pitch-deg 0.5"), 0);
  std::string config = ReadText(fs::path(MAPUNC_SOURCE_DIR) / "configs" / "mapper.yaml");
  const std::string off = "body_registration: false";
  ASSERT_NE(config.find(off), std::string::npos);
  const std::string shipped = (fs::path(MAPUNC_SOURCE_DIR) / "configs" / "mapper.yaml").string();
  config.replace(config.find(off), off.size(), "body_registration: true");
  std::ofstream(dir / "mapper.yaml") << config;

  auto map = [&](const std::string& cfg) {
    return std::system((bin + "map --drive " + drive + " --out " + (dir / "maps.db3").string() +
                        " --config " + cfg + " --body-csv " + (dir / "body.csv").string() + " > " +
                        (dir / "map.log").string() + " 2>&1")
                           .c_str());
  };
  // With the shipped configuration (registration off) there is nothing to write.
  EXPECT_NE(map(shipped), 0);
  EXPECT_NE(ReadText(dir / "map.log").find("needs bev.body_registration: true"), std::string::npos)
      << ReadText(dir / "map.log");

  ASSERT_EQ(map((dir / "mapper.yaml").string()), 0) << ReadText(dir / "map.log");
  std::ifstream csv(dir / "body.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "scene,stamp_ns,pitch_rad,roll_rad");
  int rows = 0, turned = 0;
  while (std::getline(csv, line)) {
    ++rows;
    const double pitch = std::stod(line.substr(line.rfind(',', line.rfind(',') - 1) + 1));
    const double roll = std::stod(line.substr(line.rfind(',') + 1));
    turned += pitch != 0.0 || roll != 0.0;
  }
  EXPECT_GT(rows, 10);   // one per map
  EXPECT_GT(turned, 0);  // the body moved by 0.5 degrees: rotations were found
  if (!std::getenv("MAPUNC_KEEP_TEST_FILES")) fs::remove_all(dir);
}

TEST(MapCommand, ADriveWithoutCameraFramesSaysThereIsNothingToMapAndFails) {
  // A drive of tracks and poses only (as real-tracks-boston is): its camera rows removed.
  const fs::path dir = FreshDir("mapunc-map-nocam");
  const std::string& bin = kMapunc;
  const fs::path drive = dir / "drive";
  ASSERT_EQ(SynthDrive(dir), 0);
  fs::path table;
  for (const auto& e : fs::directory_iterator(drive))
    if (e.path().filename().string().rfind("v1.0-", 0) == 0) table = e.path() / "sample_data.json";
  ASSERT_FALSE(table.empty());
  nlohmann::json rows = nlohmann::json::parse(ReadText(table)), kept = nlohmann::json::array();
  for (const auto& r : rows)
    if (r["filename"].get<std::string>().find("CAM_") == std::string::npos) kept.push_back(r);
  ASSERT_LT(kept.size(), rows.size());
  std::ofstream(table) << kept.dump();

  const std::string log = (dir / "map.log").string();
  EXPECT_NE(std::system((bin + "map --drive " + drive.string() + " --out " +
                         (dir / "maps.db3").string() + " > " + log + " 2>&1")
                            .c_str()),
            0);
  EXPECT_NE(ReadText(log).find("error: no map made: no tick of the 1 scene(s) had a camera image "
                               "(the drive has no camera frames): nothing to map"),
            std::string::npos)
      << ReadText(log);
  if (!std::getenv("MAPUNC_KEEP_TEST_FILES")) fs::remove_all(dir);
}

}  // namespace
}  // namespace mapunc
