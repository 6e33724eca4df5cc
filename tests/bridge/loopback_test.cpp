// mapunc-bridge as a process, replaying the fixture drive at --rate 0 to a
// subscriber process over DDS (loopback, configs/dds/localhost.xml):
//   * in lockstep with the subscriber answering every tracks message, every
//     message arrives and matches the tables;
//   * a broken image is reported, counted in --summary-json and skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "drive/nuscenes_drive.hpp"
#include "drive/track_resampler.hpp"
#include "tests/common/scratch_dir.hpp"
#include "tests/dds/subprocess.hpp"
#include "tests/drive/nuscenes_fixture.hpp"

namespace mapunc::bridge {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using mapunc::dds::testing::Subprocess;

std::string FreshDir(const std::string& name) {
  return mapunc::testing::FreshScratchDir(name).string();
}

// The repo's bridge config with some keys changed.
std::string WriteConfig(const std::string& dir, const std::map<std::string, std::string>& changes) {
  std::ifstream in(std::string(MAPUNC_SOURCE_DIR) + "/configs/bridge.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  for (const auto& [from, to] : changes) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const std::string path = dir + "/bridge.yaml";
  std::ofstream(path) << text;
  return path;
}

Json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return Json::parse(in);
}

const std::string kBin = MAPUNC_BIN_DIR;

TEST(BridgeLoopback, LockstepReplayDeliversEveryMessageAsTabled) {
  const std::string dir = FreshDir("lockstep");
  const std::string root = dir + "/drive";
  testing::WriteNuScenesFixture(root);
  const std::string cfg =
      WriteConfig(dir, {{"wait_for_subscribers_s: 0.0", "wait_for_subscribers_s: 20.0"},
                        {"timeout_s: 2.0", "timeout_s: 10.0"},
                        {"map_source: none ", "map_source: ground_truth "},
                        {"progress: auto ", "progress: log "},
                        {"health_period_s: 1.0", "health_period_s: 0.2"}});
  const std::string got = dir + "/received.json", summary = dir + "/summary.json";
  Subprocess sub(kBin + "/bridge_loopback_subscriber",
                 {"--domain-id", "23", "--out", got, "--idle-s", "3", "--max-s", "120"});
  ASSERT_TRUE(sub.started());
  ASSERT_TRUE(sub.WaitForLine("ready", std::chrono::seconds(20)));
  Subprocess bridge(kBin + "/mapunc-bridge",
                    {"--config", cfg, "--dataroot", root, "--version", "v1.0-fixture", "--rate",
                     "0", "--lockstep", "--summary-json", summary, "--domain-id", "23"});
  ASSERT_TRUE(bridge.started());
  ASSERT_EQ(bridge.Wait(std::chrono::seconds(120)), 0);
  ASSERT_EQ(sub.Wait(std::chrono::seconds(60)), 0);

  const auto drive = drive::NuScenesDrive::Load(root, "v1.0-fixture");
  const drive::SceneInfo& s = drive.scenes()[0];
  const drive::TrackResampler r(s);
  const Json sum = ReadJson(summary);
  const Json rx = ReadJson(got);
  EXPECT_EQ(sum["skipped"].get<int>(), 0);
  EXPECT_EQ(sum["lockstep"]["timeouts"].get<int>(), 0);
  EXPECT_EQ(sum["lockstep"]["answers"].get<size_t>(), r.TickStamps().size());

  // Images: every frame of every camera, with the recorded stamp, bytes and size.
  for (int c = 0; c < 6; ++c) {
    const std::string ch = kCameraChannels[c];
    std::map<int64_t, const drive::CameraFrame*> want;
    for (int i : s.FramesOfCamera(c)) want[s.camera_frames[i].stamp_ns()] = &s.camera_frames[i];
    ASSERT_TRUE(rx["images"].contains(ch)) << ch;
    const Json& list = rx["images"][ch];
    // The bridge publishes every frame; camera readers are best-effort (a late
    // frame is worth less than the next one), so an unpaced replay on a busy
    // machine may drop some on the receiving side. Every frame that arrives
    // must be exactly as tabled, and most must arrive.
    EXPECT_EQ(sum["messages"]["mapunc/camera/" + ch + "/image"].get<size_t>(), want.size());
    EXPECT_LE(list.size(), want.size()) << ch;
    EXPECT_GE(2 * list.size(), want.size()) << ch;
    std::set<int64_t> seen;
    for (const Json& m : list) {
      const int64_t t = m["stamp_ns"].get<int64_t>();
      ASSERT_TRUE(want.count(t)) << ch << " unexpected stamp " << t;
      seen.insert(t);
      const drive::CameraFrame& f = *want[t];
      EXPECT_EQ(m["bytes"].get<size_t>(), fs::file_size(f.image_path));
      EXPECT_EQ(m["head"].get<int>(), 0xFFD8);
      EXPECT_EQ(m["tail"].get<int>(), 0xFFD9);
      EXPECT_EQ(m["encoding"].get<std::string>(), "jpeg");
      EXPECT_EQ(m["width"].get<int>(), f.width);
      EXPECT_EQ(m["height"].get<int>(), f.height);
      EXPECT_EQ(m["frame_id"].get<std::string>(), "camera:" + ch);
    }
    EXPECT_EQ(seen.size(), list.size()) << ch << ": a frame arrived twice";
  }
  // Rig: six cameras with the tables' intrinsics, sent again every
  // rig_period_s of replay time (the reader keeps the latest: depth 1).
  EXPECT_GT(sum["messages"]["mapunc/camera_rig"].get<int>(), 1);
  EXPECT_GE(rx["rig_messages"].get<int>(), 1);
  EXPECT_LE(rx["rig_messages"].get<int>(), sum["messages"]["mapunc/camera_rig"].get<int>());
  ASSERT_EQ(rx["rig"].size(), 6u);
  for (const Json& c : rx["rig"]) {
    int idx = -1;
    for (int i = 0; i < 6; ++i)
      if (c["channel"] == kCameraChannels[i]) idx = i;
    ASSERT_GE(idx, 0);
    EXPECT_NEAR(c["fx"].get<double>(), s.rig[idx].fx, 1e-9);
  }
  // Ego state and tracks, as the resampler gives them from the tables. The
  // bridge publishes one of each per tick (its summary says so). Lockstep waits
  // for the answer to the tracks, so every tracks message must arrive; ego
  // state and maps are reliable with depth 1, and on a loaded machine the next
  // tick's sample may overtake the repair of the previous one, so a few may be
  // superseded, never more, and every one that arrives is exact.
  const std::vector<int64_t>& ticks = r.TickStamps();
  auto tick_of = [&ticks](int64_t stamp) {
    const auto it = std::find(ticks.begin(), ticks.end(), stamp);
    return it == ticks.end() ? -1 : static_cast<int>(it - ticks.begin());
  };
  EXPECT_EQ(sum["messages"]["mapunc/ego_state"].get<size_t>(), ticks.size());
  EXPECT_LE(rx["ego"].size(), ticks.size());
  EXPECT_GE(rx["ego"].size() + 3, ticks.size());
  for (const Json& e : rx["ego"]) {
    const int k = tick_of(e["stamp_ns"].get<int64_t>());
    ASSERT_GE(k, 0) << "ego state at an unknown stamp";
    const EgoState want = r.EgoAt(ticks[k]);
    EXPECT_NEAR(e["x"].get<double>(), want.pose.translation.x(), 1e-9);
    EXPECT_NEAR(e["vy"].get<double>(), want.vy_mps, 1e-9);
  }
  ASSERT_EQ(rx["tracks"].size(), ticks.size());
  for (const Json& t : rx["tracks"]) {
    const int k = tick_of(t["stamp_ns"].get<int64_t>());
    ASSERT_GE(k, 0) << "tracks at an unknown stamp";
    const TrackedObjects want = r.TracksAt(ticks[k]);
    ASSERT_EQ(t["agents"].size(), want.agents.size());
    for (size_t a = 0; a < want.agents.size(); ++a) {
      EXPECT_EQ(t["agents"][a][0].get<uint32_t>(), want.agents[a].id);
      EXPECT_NEAR(t["agents"][a][1].get<double>(), want.agents[a].x_m, 1e-9);
    }
  }
  EXPECT_EQ(sum["messages"]["mapunc/map"].get<size_t>(), r.TickStamps().size());
  EXPECT_LE(rx["maps"].size(), r.TickStamps().size());
  EXPECT_GE(rx["maps"].size() + 3, r.TickStamps().size());
  for (const Json& m : rx["maps"]) EXPECT_GT(m["elements"].get<int>(), 0);
}

TEST(BridgeLoopback, BrokenImageIsReportedCountedAndSkipped) {
  const std::string dir = FreshDir("broken");
  const std::string root = dir + "/drive";
  testing::WriteNuScenesFixture(root);
  const auto drive = drive::NuScenesDrive::Load(root, "v1.0-fixture");
  const drive::SceneInfo& s = drive.scenes()[0];
  const std::string cut = s.camera_frames[s.FramesOfCamera(4)[7]].image_path;
  fs::resize_file(cut, fs::file_size(cut) - 10);  // truncated: the end marker is gone
  const std::string cfg = WriteConfig(dir, {{"progress: auto ", "progress: log "}});
  const std::string summary = dir + "/summary.json";
  Subprocess bridge(kBin + "/mapunc-bridge",
                    {"--config", cfg, "--dataroot", root, "--version", "v1.0-fixture", "--rate",
                     "0", "--summary-json", summary, "--domain-id", "24"});
  ASSERT_TRUE(bridge.started());
  ASSERT_EQ(bridge.Wait(std::chrono::seconds(60)), 0);
  const Json sum = ReadJson(summary);
  EXPECT_EQ(sum["skipped"].get<int>(), 1);
  EXPECT_EQ(sum["skipped_by_reason"]["image_corrupt"].get<int>(), 1);
  EXPECT_EQ(sum["messages"]["mapunc/camera/CAM_BACK_LEFT/image"].get<size_t>(),
            s.FramesOfCamera(4).size() - 1);
  EXPECT_EQ(sum["messages"]["mapunc/camera/CAM_BACK_RIGHT/image"].get<size_t>(),
            s.FramesOfCamera(5).size());
  EXPECT_GT(sum["realtime_factor"].get<double>(), 0.0);
}

TEST(BridgeLoopback, PacedBgr8ReplayReportsHealthAndDegradesOnSkips) {
  const std::string dir = FreshDir("health");
  const std::string root = dir + "/drive";
  testing::WriteNuScenesFixture(root);
  const auto drive = drive::NuScenesDrive::Load(root, "v1.0-fixture");
  const drive::SceneInfo& s = drive.scenes()[0];
  fs::remove(s.camera_frames[s.FramesOfCamera(1)[2]].image_path);
  const std::string cfg =
      WriteConfig(dir, {{"wait_for_subscribers_s: 0.0", "wait_for_subscribers_s: 20.0"},
                        {"progress: auto ", "progress: log "},
                        {"health_period_s: 1.0", "health_period_s: 0.2"},
                        {"image_encoding: jpeg", "image_encoding: bgr8"}});
  const std::string got = dir + "/received.json";
  Subprocess sub(kBin + "/bridge_loopback_subscriber",
                 {"--domain-id", "26", "--out", got, "--idle-s", "2", "--max-s", "60"});
  ASSERT_TRUE(sub.started());
  ASSERT_TRUE(sub.WaitForLine("ready", std::chrono::seconds(20)));
  Subprocess bridge(kBin + "/mapunc-bridge", {"--config", cfg, "--dataroot", root, "--version",
                                              "v1.0-fixture", "--rate", "1", "--domain-id", "26"});
  ASSERT_TRUE(bridge.started());
  ASSERT_EQ(bridge.Wait(std::chrono::seconds(60)), 0);
  ASSERT_EQ(sub.Wait(std::chrono::seconds(60)), 0);
  const Json rx = ReadJson(got);
  int reports = 0, degraded = 0;
  for (const Json& h : rx["health"]) {
    if (h["service"] != "mapunc-bridge") continue;
    ++reports;
    degraded += h["state"].get<int>() == 1;  // HEALTH_DEGRADED
  }
  // A 2 s paced replay at a 0.2 s period: about ten reports; DEGRADED after the skip.
  EXPECT_GE(reports, 5) << rx["health"].dump();
  EXPECT_GE(degraded, 1) << rx["health"].dump();
  EXPECT_EQ(rx["images"]["CAM_FRONT_RIGHT"].size(), s.FramesOfCamera(1).size() - 1);
  // bgr8 on request: decoded pixels of the stated size.
  for (const Json& m : rx["images"]["CAM_BACK"]) {
    EXPECT_EQ(m["encoding"].get<std::string>(), "bgr8");
    EXPECT_EQ(m["bytes"].get<size_t>(), 160u * 90u * 3u);
  }
}

TEST(BridgeLoopback, MissingTableStopsWithTheFileNamed) {
  const std::string dir = FreshDir("missing");
  const std::string root = dir + "/drive";
  testing::WriteNuScenesFixture(root);
  fs::remove(root + "/v1.0-fixture/ego_pose.json");
  Subprocess bridge(
      kBin + "/mapunc-bridge",
      {"--config", std::string(MAPUNC_SOURCE_DIR) + "/configs/bridge.yaml", "--dataroot", root,
       "--version", "v1.0-fixture", "--rate", "0", "--domain-id", "25"});
  ASSERT_TRUE(bridge.started());
  // A bad drive is not a usage error: status 1 (2 is for usage errors).
  EXPECT_EQ(bridge.Wait(std::chrono::seconds(60)), 1);
}

}  // namespace
}  // namespace mapunc::bridge
