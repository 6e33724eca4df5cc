// The project's own nuScenes reader and map-expansion parser (drive/) read a
// generated drive: scenes, conditions, frames, annotations, and ground-truth
// map elements of every class around the ego.
#include <gtest/gtest.h>

#include <filesystem>

#include "drive/ground_truth_map.hpp"
#include "drive/map_expansion.hpp"
#include "drive/nuscenes_drive.hpp"
#include "tests/synth/test_drive.hpp"

namespace mapunc::synth {
namespace {

TEST(SynthReaderRoundTrip, DriveReaderAndGroundTruthExtractionReadTheGeneratedDrive) {
  const auto dir = testing::ScratchDir("reader");
  SynthOptions o;
  o.out_dir = dir.string();
  o.seed = 5;
  o.scenes = 3;
  o.duration_s = 4.0;
  o.write_images = false;  // the reader does not open images
  GenerateDrive(o);
  const auto drive = drive::NuScenesDrive::Load(dir.string(), "v1.0-synth");
  ASSERT_EQ(drive.scenes().size(), 3u);
  const char* conds[3] = {"day", "night", "rain"};
  int counts[4] = {0, 0, 0, 0};
  for (size_t k = 0; k < 3; ++k) {
    const auto& s = drive.scenes()[k];
    EXPECT_EQ(s.condition, conds[k]);
    EXPECT_EQ(s.samples.size(), 8u);
    EXPECT_EQ(s.camera_frames.size(), 6u * (7 * 6 + 1));
    size_t annotations = 0;
    for (const auto& smp : s.samples) annotations += smp.annotations.size();
    EXPECT_GT(annotations, 0u);
    const auto map = drive::MapExpansion::Load(drive.MapExpansionPath(s.location));
    const Pose3 ego = s.EgoPoseAt(s.samples[4].stamp_ns());
    const auto elements = drive::ExtractGroundTruth(map, ego.Planar());
    for (const auto& e : elements) ++counts[static_cast<int>(e.Label())];
  }
  EXPECT_GT(counts[static_cast<int>(MapClass::kDivider)], 0);
  EXPECT_GT(counts[static_cast<int>(MapClass::kBoundary)], 0);
  EXPECT_GT(counts[static_cast<int>(MapClass::kCenterline)], 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mapunc::synth
