// Finding the drive a run plays: its one version directory, and a clear
// refusal of a directory holding several.
#include "run/run_drive.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/args.hpp"
#include "tests/drive/nuscenes_fixture.hpp"

namespace mapunc::run {
namespace {

namespace fs = std::filesystem;

class RunDrive : public ::testing::Test {
 protected:
  RunDrive() { fs::create_directories(root_); }
  ~RunDrive() override { fs::remove_all(root_); }
  void AddVersion(const std::string& v) {
    fs::create_directories(root_ + "/" + v);
    std::ofstream(root_ + "/" + v + "/scene.json") << "[]";
  }
  const std::string root_ =
      ::testing::TempDir() + "/mapunc-run-drive-" + std::to_string(::getpid());
};

TEST_F(RunDrive, FindsTheOneVersionDirectoryHoldingAScenesTable) {
  EXPECT_EQ(FindDriveVersion(root_), "");
  fs::create_directories(root_ + "/maps");  // no scene.json: not a version
  AddVersion("v1.0-mini");
  EXPECT_EQ(FindDriveVersion(root_), "v1.0-mini");
  AddVersion("v1.0-trainval");
  EXPECT_EQ(FindDriveVersion(root_), "?");
  EXPECT_EQ(FindDriveVersion(root_ + "/missing"), "");
}

TEST_F(RunDrive, EnsureDriveTakesTheOnlyVersionWithoutGeneratingOne) {
  AddVersion("v1.0-mini");
  RunOptions o;
  o.drive = root_;
  o.self = "/nonexistent/mapunc";  // would fail if it tried to generate a drive
  EnsureDrive(&o);
  EXPECT_EQ(o.version, "v1.0-mini");
}

TEST_F(RunDrive, EnsureDriveRefusesADriveWithSeveralVersions) {
  AddVersion("v1.0-mini");
  AddVersion("v1.0-trainval");
  RunOptions o;
  o.drive = root_;
  EXPECT_THROW(EnsureDrive(&o), ArgError);
}

TEST_F(RunDrive, EnsureDriveRefusesASceneTheDriveDoesNotHaveByName) {
  testing::WriteNuScenesFixture(root_);
  RunOptions o;
  o.drive = root_;
  o.self = "/nonexistent/mapunc";
  o.scenes = {"scene-fixture"};
  EnsureDrive(&o);  // the fixture's own scene
  o.scenes = {"scene-fixture", "scene-nope"};
  try {
    EnsureDrive(&o);
    ADD_FAILURE() << "an unknown scene was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("scene 'scene-nope' is not in"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mapunc::run
