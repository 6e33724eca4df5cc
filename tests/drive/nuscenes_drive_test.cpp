#include "drive/nuscenes_drive.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/common/scratch_dir.hpp"
#include "tests/drive/nuscenes_fixture.hpp"

namespace mapunc::drive {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string FreshDir(const std::string& name) {
  return mapunc::testing::FreshScratchDir(name).string();
}

Json ReadTable(const std::string& root, const std::string& name) {
  std::ifstream in(root + "/v1.0-fixture/" + name + ".json");
  return Json::parse(in);
}

void WriteTable(const std::string& root, const std::string& name, const Json& j) {
  std::ofstream(root + "/v1.0-fixture/" + name + ".json") << j.dump();
}

std::string LoadError(const std::string& root) {
  try {
    NuScenesDrive::Load(root, "v1.0-fixture");
  } catch (const DriveError& e) {
    return e.what();
  }
  return "";
}

TEST(NuScenesDrive, CountsAndOrderMatchTheTables) {
  const std::string root = FreshDir("counts");
  const testing::FixtureCounts counts = testing::WriteNuScenesFixture(root);
  const NuScenesDrive drive = NuScenesDrive::Load(root, "v1.0-fixture");
  ASSERT_EQ(drive.scenes().size(), 1u);
  const SceneInfo& s = drive.scenes()[0];
  EXPECT_EQ(s.name, "scene-fixture");
  EXPECT_EQ(s.location, "test-town");
  EXPECT_EQ(s.condition, "night");
  ASSERT_EQ(static_cast<int>(s.samples.size()), counts.samples);
  EXPECT_EQ(static_cast<int>(s.camera_frames.size()), counts.camera_frames);
  EXPECT_EQ(drive.CameraFrameCount(), s.camera_frames.size());
  int keys = 0, anns = 0;
  for (const auto& f : s.camera_frames) keys += f.is_key_frame;
  for (const auto& smp : s.samples) anns += static_cast<int>(smp.annotations.size());
  EXPECT_EQ(keys, counts.key_camera_frames);
  EXPECT_EQ(keys, 6 * counts.samples);
  EXPECT_EQ(anns, counts.annotations);
  for (size_t i = 1; i < s.samples.size(); ++i)
    EXPECT_LT(s.samples[i - 1].timestamp_us, s.samples[i].timestamp_us);
  for (size_t i = 1; i < s.camera_frames.size(); ++i)
    EXPECT_LE(s.camera_frames[i - 1].timestamp_us, s.camera_frames[i].timestamp_us);
  for (size_t i = 1; i < s.ego_poses.size(); ++i)
    EXPECT_LT(s.ego_poses[i - 1].timestamp_us, s.ego_poses[i].timestamp_us);

  // Every camera row of sample_data appears once, with the table's values.
  const Json sd = ReadTable(root, "sample_data");
  const Json ep = ReadTable(root, "ego_pose");
  std::map<std::string, Json> ep_by_token, sd_by_token;
  for (const Json& r : ep) ep_by_token[r["token"]] = r;
  int camera_rows = 0;
  std::set<int64_t> pose_times;
  for (const Json& r : sd) {
    pose_times.insert(ep_by_token[r["ego_pose_token"]]["timestamp"].get<int64_t>());
    if (r["filename"].get<std::string>().find("CAM_") == std::string::npos) continue;
    sd_by_token[r["token"]] = r;
    ++camera_rows;
  }
  EXPECT_EQ(camera_rows, counts.camera_frames);
  EXPECT_EQ(s.ego_poses.size(), pose_times.size());  // camera and lidar poses, deduplicated
  for (const CameraFrame& f : s.camera_frames) {
    ASSERT_TRUE(sd_by_token.count(f.token)) << f.token;
    const Json& r = sd_by_token[f.token];
    EXPECT_EQ(f.filename, r["filename"].get<std::string>());
    EXPECT_EQ(f.image_path, (fs::path(root) / f.filename).lexically_normal().string());
    EXPECT_TRUE(fs::exists(f.image_path));
    EXPECT_EQ(f.timestamp_us, r["timestamp"].get<int64_t>());
    EXPECT_EQ(f.stamp_ns(), 1000 * f.timestamp_us);
    EXPECT_EQ(f.is_key_frame, r["is_key_frame"].get<bool>());
    EXPECT_EQ(f.width, 160);
    EXPECT_EQ(f.height, 90);
    EXPECT_NE(f.filename.find(f.channel), std::string::npos);
    EXPECT_EQ(f.channel, kCameraChannels[f.camera_index]);
    const Json& pose = ep_by_token[r["ego_pose_token"]];
    EXPECT_NEAR(f.ego_pose.translation.x(), pose["translation"][0].get<double>(), 1e-9);
    EXPECT_NEAR(f.ego_pose.translation.y(), pose["translation"][1].get<double>(), 1e-9);
    EXPECT_GT(f.calibration.fx, 0.0);
    EXPECT_EQ(f.calibration.width, 160);
  }
  for (int c = 0; c < 6; ++c) {
    EXPECT_TRUE(s.has_camera[c]);
    EXPECT_EQ(s.rig[c].channel, kCameraChannels[c]);
    for (int idx : s.FramesOfCamera(c)) EXPECT_EQ(s.camera_frames[idx].camera_index, c);
  }
  // CAM_BACK's calibration as written: fx = 809.221 / 10, translation x = 0.0283.
  EXPECT_NEAR(s.rig[3].fx, 80.9221, 1e-9);
  EXPECT_NEAR(s.rig[3].sensor_to_ego.translation.x(), 0.0283, 1e-12);
}

TEST(NuScenesDrive, SelectScenesTakesTheNamedOnesOrAllAndRefusesAnUnknownOneByName) {
  const std::string root = FreshDir("select");
  testing::WriteNuScenesFixture(root);
  const NuScenesDrive drive = NuScenesDrive::Load(root, "v1.0-fixture");
  ASSERT_FALSE(drive.scenes().empty());
  const std::string name = drive.scenes()[0].name;
  EXPECT_EQ(drive.SelectScenes({}).size(), drive.scenes().size());
  const auto named = drive.SelectScenes({name, name});
  ASSERT_EQ(named.size(), 1u);
  EXPECT_EQ(named[0], &drive.scenes()[0]);
  try {
    (void)drive.SelectScenes({name, "scene-nope"});
    ADD_FAILURE() << "an unknown scene was accepted";
  } catch (const DriveError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene 'scene-nope' is not in"), std::string::npos) << what;
    EXPECT_NE(what.find("(scenes: " + name), std::string::npos) << what;
  }
}

TEST(NuScenesDrive, AnnotationsKeepNuScenesConventions) {
  const std::string root = FreshDir("annotations");
  testing::WriteNuScenesFixture(root);
  const NuScenesDrive drive = NuScenesDrive::Load(root, "v1.0-fixture");
  const SceneInfo& s = drive.scenes()[0];
  std::map<std::string, int> per_instance;
  for (const Sample& smp : s.samples)
    for (const Annotation& a : smp.annotations) {
      ++per_instance[a.instance_token];
      EXPECT_EQ(a.timestamp_us, smp.timestamp_us);
      EXPECT_GE(a.instance_id, 1u);
      if (a.instance_token == "inst-car") {
        EXPECT_EQ(a.category, "vehicle.car");
        EXPECT_EQ(a.cls, AgentClass::kVehicle);
        EXPECT_DOUBLE_EQ(a.width_m(), 1.9);  // size is [w, l, h]
        EXPECT_DOUBLE_EQ(a.length_m(), 4.5);
        const double t = 1e-6 * static_cast<double>(a.timestamp_us - s.samples[0].timestamp_us);
        EXPECT_NEAR(a.yaw(), testing::FixtureTruth::CarPose(t).z(), 1e-9);
      }
      if (a.instance_token == "inst-ped") {
        EXPECT_EQ(a.cls, AgentClass::kPedestrian);
      }
      if (a.instance_token == "inst-bike") {
        EXPECT_EQ(a.cls, AgentClass::kCyclist);
      }
      if (a.instance_token == "inst-barrier") {
        EXPECT_EQ(a.cls, AgentClass::kOther);
      }
      EXPECT_EQ(a.visibility.rfind("v", 0), 0u);
    }
  EXPECT_EQ(per_instance["inst-car"], 5);
  EXPECT_EQ(per_instance["inst-ped"], 3);
  EXPECT_EQ(per_instance["inst-bike"], 1);
}

TEST(NuScenesDrive, EgoPoseInterpolationAndCameraSets) {
  const std::string root = FreshDir("ego");
  testing::WriteNuScenesFixture(root);
  const NuScenesDrive drive = NuScenesDrive::Load(root, "v1.0-fixture");
  const SceneInfo& s = drive.scenes()[0];
  const int64_t t0 = s.samples[0].stamp_ns();
  for (double t = 0.0; t <= 2.0; t += 0.037) {
    const Pose3 p = s.EgoPoseAt(t0 + static_cast<int64_t>(t * 1e9));
    const Eigen::Vector3d truth = testing::FixtureTruth::EgoPose(t);
    EXPECT_NEAR(p.translation.x(), truth.x(), 2e-3);
    EXPECT_NEAR(p.translation.y(), truth.y(), 2e-3);
    EXPECT_NEAR(YawOf(p.rotation), truth.z(), 1e-4);
  }
  for (const Sample& smp : s.samples) {
    const CameraSet set = s.NearestCameraSet(smp.stamp_ns());
    EXPECT_EQ(set.Count(), 6);
    for (int c = 0; c < 6; ++c) {
      ASSERT_GE(set.frame_index[c], 0);
      const CameraFrame& f = s.camera_frames[set.frame_index[c]];
      EXPECT_TRUE(f.is_key_frame);
      EXPECT_EQ(f.sample_token, smp.token);
    }
  }
  EXPECT_EQ(s.NearestCameraSet(t0 - 1'000'000'000).Count(), 0);  // 1 s before: nothing near
}

TEST(NuScenesDrive, CategoryAndConditionMapping) {
  EXPECT_EQ(AgentClassOfCategory("vehicle.bus.rigid"), AgentClass::kVehicle);
  EXPECT_EQ(AgentClassOfCategory("vehicle.motorcycle"), AgentClass::kCyclist);
  EXPECT_EQ(AgentClassOfCategory("vehicle.bicycle"), AgentClass::kCyclist);
  EXPECT_EQ(AgentClassOfCategory("human.pedestrian.police_officer"), AgentClass::kPedestrian);
  EXPECT_EQ(AgentClassOfCategory("animal"), AgentClass::kOther);
  EXPECT_EQ(ConditionOfDescription("Night, big street, bus stop"), "night");
  EXPECT_EQ(ConditionOfDescription("Rain, parked cars"), "rain");
  EXPECT_EQ(ConditionOfDescription("Nighttime? no: night and RAIN"), "night");
  EXPECT_EQ(ConditionOfDescription("Train station, drain"), "day");  // whole words only
}

TEST(NuScenesDrive, MissingTableNamesTheFile) {
  const std::string root = FreshDir("missing");
  testing::WriteNuScenesFixture(root);
  fs::remove(root + "/v1.0-fixture/sample_annotation.json");
  const std::string err = LoadError(root);
  EXPECT_NE(err.find("sample_annotation.json"), std::string::npos) << err;
  EXPECT_NE(err.find("missing"), std::string::npos) << err;
}

TEST(NuScenesDrive, MalformedJsonNamesTheFile) {
  const std::string root = FreshDir("malformed");
  testing::WriteNuScenesFixture(root);
  std::ofstream(root + "/v1.0-fixture/scene.json") << "[{\"token\": \"scene-0\", \"name\":";
  const std::string err = LoadError(root);
  EXPECT_NE(err.find("scene.json"), std::string::npos) << err;
  EXPECT_NE(err.find("malformed JSON"), std::string::npos) << err;
}

TEST(NuScenesDrive, DanglingTokenNamesRecordFieldAndToken) {
  const std::string root = FreshDir("dangling");
  testing::WriteNuScenesFixture(root);
  Json sd = ReadTable(root, "sample_data");
  sd[7]["ego_pose_token"] = "no-such-pose";
  const std::string bad = sd[7]["token"];
  WriteTable(root, "sample_data", sd);
  const std::string err = LoadError(root);
  EXPECT_NE(err.find("sample_data.json"), std::string::npos) << err;
  EXPECT_NE(err.find(bad), std::string::npos) << err;
  EXPECT_NE(err.find("ego_pose_token"), std::string::npos) << err;
  EXPECT_NE(err.find("no-such-pose"), std::string::npos) << err;
  EXPECT_NE(err.find("dangling"), std::string::npos) << err;
}

TEST(NuScenesDrive, WrongFieldTypeIsReported) {
  const std::string root = FreshDir("type");
  testing::WriteNuScenesFixture(root);
  Json ann = ReadTable(root, "sample_annotation");
  ann[0]["size"] = {1.0, 2.0};
  WriteTable(root, "sample_annotation", ann);
  const std::string err = LoadError(root);
  EXPECT_NE(err.find("sample_annotation.json"), std::string::npos) << err;
  EXPECT_NE(err.find("'size'"), std::string::npos) << err;
}

TEST(NuScenesDrive, MissingVersionDirectory) {
  const std::string root = FreshDir("noversion");
  testing::WriteNuScenesFixture(root);
  try {
    NuScenesDrive::Load(root, "v1.0-mini");
    FAIL() << "expected DriveError";
  } catch (const DriveError& e) {
    EXPECT_NE(std::string(e.what()).find("v1.0-mini"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mapunc::drive
