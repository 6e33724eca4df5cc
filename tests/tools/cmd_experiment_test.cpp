// `mapunc experiment uncertainty` as other tools read it: the rows and their counts in --json,
// the perturbed rows pooling their draws, and the rows a drive cannot give left out with the
// reason (docs/predictor.md, "Experiment").
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/common/scratch_dir.hpp"
#include "tests/support/read_text.hpp"

namespace mapunc {
namespace {

namespace fs = std::filesystem;

using mapunc::testing::ReadText;

class ExperimentCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::FreshScratchDir("experiment");
    Synth(1);
  }
  // 7 s per scene: every agent of the middle second has its 2 s of history and 3 s of future.
  void Synth(int scenes) {
    drive_ = (dir_ / ("drive-" + std::to_string(scenes))).string();
    ASSERT_EQ(std::system((bin_ + "synth --out " + drive_ + " --seed 3 --scenes " +
                           std::to_string(scenes) + " --duration-s 7 > " +
                           (dir_ / "synth.log").string() + " 2>&1")
                              .c_str()),
              0)
        << ReadText(dir_ / "synth.log");
  }
  const std::string& drive() const { return drive_; }

  // The shipped perturbation with `draws` draws per tick.
  std::string PerturbationWithDraws(int draws) const {
    std::string cfg = ReadText(fs::path(MAPUNC_SOURCE_DIR) / "configs" / "map_perturbation.yaml");
    const size_t at = cfg.find("  draws: ");
    EXPECT_NE(at, std::string::npos);
    cfg.replace(at, cfg.find('\n', at) - at, "  draws: " + std::to_string(draws));
    const fs::path out = dir_ / ("perturbation-" + std::to_string(draws) + ".yaml");
    std::ofstream(out) << cfg;
    return out.string();
  }

  // Runs the experiment without the online rows; its --json, or null when it failed.
  nlohmann::json Run(const std::string& extra) const {
    const fs::path json = dir_ / "exp.json", log = dir_ / "exp.log";
    fs::remove(json);
    const int rc =
        std::system((bin_ + "experiment uncertainty --drive " + drive() + " --no-online --json " +
                     json.string() + " " + extra + " > " + log.string() + " 2>&1")
                        .c_str());
    EXPECT_EQ(rc, 0) << ReadText(log);
    if (rc != 0 || !fs::exists(json)) return nullptr;
    return nlohmann::json::parse(ReadText(json));
  }

  fs::path dir_;
  std::string drive_;
  const std::string bin_ = std::string(MAPUNC_BIN_DIR) + "/mapunc ";
};

TEST_F(ExperimentCommand, ThePerturbedRowsPoolTheirDrawsOnTheSameSamples) {
  const nlohmann::json one = Run("--perturbation-config " + PerturbationWithDraws(1));
  const nlohmann::json three = Run("--perturbation-config " + PerturbationWithDraws(3));
  ASSERT_FALSE(one.is_null());
  ASSERT_FALSE(three.is_null());
  for (const char* part : {"rows", "agents"}) {
    const int64_t n = three[part]["no_map"]["count"];
    ASSERT_GT(n, 0) << part;
    EXPECT_EQ(three[part]["gt_map"]["count"], n) << part;
    EXPECT_EQ(three[part]["constant_velocity"]["count"], n) << part;
    EXPECT_EQ(three[part]["perturbed_no_unc"]["count"], 3 * n) << part;
    EXPECT_EQ(three[part]["perturbed_oracle_unc"]["count"], 3 * n) << part;
    EXPECT_EQ(one[part]["perturbed_no_unc"]["count"], n) << part;
    // Draw 0 is the single draw itself, so pooling never hides its misses.
    const double pooled_misses = three[part]["perturbed_no_unc"]["MR"].get<double>() * 3 * n;
    const double single_misses = one[part]["perturbed_no_unc"]["MR"].get<double>() * n;
    EXPECT_GE(pooled_misses + 1e-9, single_misses) << part;
  }
  // Every draw perturbs every element of every scored tick, each its own way.
  EXPECT_EQ(three["perturbation"]["draws"], 3);
  EXPECT_EQ(three["perturbation"]["elements"], 3 * one["perturbation"]["elements"].get<int64_t>());
  EXPECT_NE(three["perturbation"]["dropped"], 3 * one["perturbation"]["dropped"].get<int64_t>());
  EXPECT_NE(three["omitted"]["online_unc"].get<std::string>().find("not asked for"),
            std::string::npos);
  // Which predictor made the rows.
  EXPECT_EQ(three["predictor"]["mode_selection"], "coverage");
  EXPECT_NE(three["predictor"]["config"].get<std::string>().find("predictor.yaml"),
            std::string::npos);
}

TEST_F(ExperimentCommand, ADriveWithoutMapExpansionLeavesTheMapRowsOutAndSaysWhy) {
  fs::remove_all(fs::path(drive()) / "maps" / "expansion");
  const nlohmann::json j = Run("");
  ASSERT_FALSE(j.is_null());
  EXPECT_GT(j["rows"]["no_map"]["count"].get<int64_t>(), 0);
  EXPECT_TRUE(j["rows"].contains("constant_velocity"));
  for (const char* row : {"gt_map", "perturbed_no_unc", "perturbed_oracle_unc"}) {
    EXPECT_FALSE(j["rows"].contains(row)) << row;
    ASSERT_TRUE(j["omitted"].contains(row)) << row;
    EXPECT_NE(j["omitted"][row].get<std::string>().find("no map expansion"), std::string::npos)
        << j["omitted"][row];
  }
  EXPECT_FALSE(j.contains("perturbation"));
}

// Runs the experiment with `args`: its exit code, and its stdout and stderr in `out`.
int RunRaw(const std::string& bin, const std::string& args, const fs::path& log, std::string* out) {
  const int rc = std::system(
      (bin + "experiment uncertainty " + args + " > " + log.string() + " 2>&1").c_str());
  *out = ReadText(log);
  return rc;
}

TEST_F(ExperimentCommand, AnUnknownSceneIsAnErrorThatNamesTheScenesThereAre) {
  std::string out;
  EXPECT_NE(RunRaw(bin_, "--drive " + drive() + " --no-online --scene scene-9999",
                   dir_ / "unknown.log", &out),
            0);
  EXPECT_NE(out.find("scene 'scene-9999' is not in"), std::string::npos) << out;
  EXPECT_NE(out.find("(scenes: scene-0001)"), std::string::npos) << out;
  EXPECT_EQ(out.find("ticks"), std::string::npos) << out;  // nothing was run
}

TEST_F(ExperimentCommand, AnOutputThatCannotBeWrittenStopsTheRunBeforeItStarts) {
  for (const char* option : {"--json", "--samples"}) {
    std::string out;
    const std::string bad = (dir_ / "no-such-dir" / "out").string();
    EXPECT_NE(RunRaw(bin_, "--drive " + drive() + " --no-online " + option + " " + bad,
                     dir_ / "unwritable.log", &out),
              0)
        << option;
    EXPECT_NE(out.find(std::string("cannot write ") + option + " " + bad), std::string::npos)
        << out;
    EXPECT_EQ(out.find("ticks"), std::string::npos) << option << ": " << out;
  }
}

TEST_F(ExperimentCommand, EachSceneIsScoredOnItsOwnAndThePoolIsTheirSum) {
  Synth(2);
  const nlohmann::json j = Run("");
  ASSERT_FALSE(j.is_null());
  ASSERT_EQ(j["by_scene"].size(), 2u) << j["by_scene"];
  for (const char* part : {"rows", "agents"})
    for (const char* row : {"gt_map", "no_map", "perturbed_oracle_unc", "constant_velocity"}) {
      int64_t count = 0;
      double misses = 0.0, fde = 0.0;
      for (const auto& [scene, figures] : j["by_scene"].items()) {
        const nlohmann::json& s = figures[part][row];
        const int64_t n = s["count"];
        EXPECT_GT(n, 0) << scene << " " << part << " " << row;
        count += n;
        misses += s["MR"].get<double>() * n;
        fde += s["minFDE"].get<double>() * n;
      }
      const nlohmann::json& pool = j[part][row];
      EXPECT_EQ(pool["count"], count) << part << " " << row;
      EXPECT_NEAR(pool["MR"].get<double>() * count, misses, 1e-6) << part << " " << row;
      EXPECT_NEAR(pool["minFDE"].get<double>() * count, fde, 1e-6 * count) << part << " " << row;
    }
}

}  // namespace
}  // namespace mapunc
