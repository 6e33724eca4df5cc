// Same seed and options -> byte-identical drive, whatever the thread count.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "tests/synth/test_drive.hpp"

namespace mapunc::synth {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> AllFiles(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file())
      out[fs::relative(e.path(), root).string()] = testing::ReadBytes(e.path());
  return out;
}

SynthOptions Short(const fs::path& dir, int threads) {
  SynthOptions o;
  o.out_dir = dir.string();
  o.seed = 42;
  o.scenes = 2;
  o.duration_s = 2.0;
  o.conditions = {Condition::kNight, Condition::kRain};
  o.threads = threads;
  return o;
}

TEST(SynthDeterminism, SameSeedSameBytesAcrossRunsAndThreadCounts) {
  const fs::path a = testing::ScratchDir("det_a"), b = testing::ScratchDir("det_b");
  GenerateDrive(Short(a, 2));
  GenerateDrive(Short(b, 1));
  const auto fa = AllFiles(a), fb = AllFiles(b);
  ASSERT_GT(fa.size(), 100u);
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    auto it = fb.find(name);
    ASSERT_NE(it, fb.end()) << name;
    EXPECT_TRUE(bytes == it->second) << name << " differs";
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(SynthDeterminism, RealisticDriveIsByteIdenticalAcrossRunsAndThreadCounts) {
  const fs::path a = testing::ScratchDir("real_a"), b = testing::ScratchDir("real_b");
  SynthOptions oa = Short(a, 2), ob = Short(b, 1);
  oa.realism = ob.realism = RealisticAmounts();
  oa.scenes = ob.scenes = 1;
  oa.conditions = ob.conditions = {Condition::kDay};
  GenerateDrive(oa);
  GenerateDrive(ob);
  const auto fa = AllFiles(a), fb = AllFiles(b);
  ASSERT_GT(fa.size(), 50u);
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    auto it = fb.find(name);
    ASSERT_NE(it, fb.end()) << name;
    EXPECT_TRUE(bytes == it->second) << name << " differs";
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(SynthDeterminism, OtherSeedOtherDrive) {
  const fs::path a = testing::ScratchDir("seed_a"), b = testing::ScratchDir("seed_b");
  SynthOptions oa = Short(a, 2), ob = Short(b, 2);
  oa.write_images = ob.write_images = false;
  ob.seed = 43;
  GenerateDrive(oa);
  GenerateDrive(ob);
  EXPECT_NE(testing::ReadBytes(a / "v1.0-synth" / "ego_pose.json"),
            testing::ReadBytes(b / "v1.0-synth" / "ego_pose.json"));
  EXPECT_NE(testing::ReadBytes(a / "maps" / "expansion" / "synth-city.json"),
            testing::ReadBytes(b / "maps" / "expansion" / "synth-city.json"));
  fs::remove_all(a);
  fs::remove_all(b);
}

}  // namespace
}  // namespace mapunc::synth
