// The replay library without DDS: plan order, pacing, options, summary JSON,
// image checks, and the runner on the fixture drive through a recording sink.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "bridge/bridge_options.hpp"
#include "bridge/image_loader.hpp"
#include "bridge/pacer.hpp"
#include "bridge/replay_plan.hpp"
#include "bridge/replay_runner.hpp"
#include "bridge/replay_summary.hpp"
#include "common/time.hpp"
#include "drive/track_resampler.hpp"
#include "tests/common/scratch_dir.hpp"
#include "tests/drive/nuscenes_fixture.hpp"

namespace mapunc::bridge {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  return mapunc::testing::FreshScratchDir(name).string();
}

BridgeOptions RepoOptions() {
  ConfigReader cfg =
      ConfigReader::FromFile(std::string(MAPUNC_SOURCE_DIR) + "/configs/bridge.yaml");
  BridgeOptions o = ParseBridgeOptions(cfg);
  o.progress = ProgressMode::kOff;
  return o;
}

struct Recorded {
  enum Kind { kRig, kImage, kEgo, kTracks, kMap } kind;
  int64_t stamp_ns;
  std::string channel;
  size_t size = 0;
};

class RecordingSink : public ReplaySink {
 public:
  std::vector<Recorded> events;
  std::vector<uint8_t> buffer;
  bool answer = true;
  int waits = 0;
  bool PublishRig(const std::vector<CameraCalibration>& rig, int64_t stamp_ns) override {
    events.push_back({Recorded::kRig, stamp_ns, std::to_string(rig.size())});
    return true;
  }
  ImageResult PublishImage(const drive::CameraFrame& f, int64_t stamp_ns) override {
    ImageResult r = ReadImageFile(f.image_path, f.fileformat, 4320000, buffer);
    if (r.ok()) events.push_back({Recorded::kImage, stamp_ns, f.channel, buffer.size()});
    return r;
  }
  bool PublishEgo(const EgoState& e) override {
    events.push_back({Recorded::kEgo, e.stamp_ns, ""});
    return true;
  }
  bool PublishTracks(const TrackedObjects& t) override {
    events.push_back({Recorded::kTracks, t.stamp_ns, "", t.agents.size()});
    return true;
  }
  bool PublishMap(const VectorMap& m) override {
    events.push_back({Recorded::kMap, m.stamp_ns, "", m.elements.size()});
    return true;
  }
  bool WaitForAnswer(int64_t, int64_t, std::chrono::nanoseconds) override {
    ++waits;
    return answer;
  }
};

bool NoSleep(std::chrono::nanoseconds) { return true; }

TEST(ReplayPlan, MergesFramesAndTicksInTimeOrder) {
  const std::string root = FreshDir("plan");
  testing::WriteNuScenesFixture(root);
  const auto drive = drive::NuScenesDrive::Load(root, "v1.0-fixture");
  const drive::SceneInfo& s = drive.scenes()[0];
  const drive::TrackResampler r(s);
  const ScenePlan p = PlanScene(s, r.TickStamps());
  ASSERT_EQ(p.events.size(), s.camera_frames.size() + r.TickStamps().size());
  EXPECT_EQ(p.image_count(), s.camera_frames.size());
  for (size_t i = 1; i < p.events.size(); ++i) {
    EXPECT_LE(p.events[i - 1].t_ns, p.events[i].t_ns);
    if (p.events[i - 1].t_ns == p.events[i].t_ns) {
      EXPECT_FALSE(p.events[i - 1].kind == ReplayEvent::kTick &&
                   p.events[i].kind == ReplayEvent::kImage);
    }
  }
  EXPECT_EQ(p.start_ns, std::min(s.camera_frames.front().stamp_ns(), r.TickStamps().front()));
}

TEST(Pacer, RealTimeAndFasterDeadlines) {
  std::vector<int64_t> slept;
  Pacer p(2.0, [&](std::chrono::nanoseconds d) {
    slept.push_back(d.count());
    return true;
  });
  p.Reanchor(1'000'000'000);
  const int64_t due = p.DueMonoNs(1'000'000'000 + 400'000'000);
  EXPECT_NEAR(static_cast<double>(due - p.DueMonoNs(1'000'000'000)), 200'000'000.0, 1.0);
  EXPECT_TRUE(p.WaitFor(1'000'000'000 + 400'000'000));
  ASSERT_EQ(slept.size(), 1u);
  EXPECT_GT(slept[0], 100'000'000);  // most of the 200 ms are still ahead
  EXPECT_LE(slept[0], 200'000'000);
  Pacer unpaced(0.0, [&](std::chrono::nanoseconds) {
    ADD_FAILURE() << "rate 0 never sleeps";
    return true;
  });
  unpaced.Reanchor(0);
  EXPECT_TRUE(unpaced.WaitFor(1'000'000'000'000));
  Pacer stopping(1.0, [](std::chrono::nanoseconds) { return false; });
  stopping.Reanchor(0);
  EXPECT_FALSE(stopping.WaitFor(1'000'000'000));
}

TEST(BridgeOptions, RepoConfigParsesAndFlagsOverride) {
  BridgeOptions o = RepoOptions();
  EXPECT_EQ(o.rate, 1.0);
  EXPECT_FALSE(o.lockstep.enabled);
  EXPECT_EQ(o.encoding, ImageEncoding::kJpeg);
  EXPECT_EQ(o.map_source, MapSource::kNone);
  EXPECT_EQ(o.resample.rate_hz, 10.0);
  EXPECT_EQ(o.rig_period_s, 1.0);
  const char* argv[] = {"mapunc-bridge",
                        "--config",
                        "x.yaml",
                        "--dataroot",
                        "/d",
                        "--version",
                        "v1.0-mini",
                        "--scene",
                        "a",
                        "--scene",
                        "b",
                        "--rate",
                        "0",
                        "--lockstep",
                        "--loop",
                        "--summary-json",
                        "/tmp/s.json",
                        "--domain-id",
                        "27",
                        "--start-on-signal"};
  const Args args(20, const_cast<char**>(argv), BridgeValueFlags(), BridgeBoolFlags());
  ApplyBridgeArgs(o, args);
  EXPECT_EQ(o.dataroot, "/d");
  EXPECT_EQ(o.version, "v1.0-mini");
  EXPECT_EQ(o.scenes, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(o.rate, 0.0);
  EXPECT_TRUE(o.lockstep.enabled);
  EXPECT_TRUE(o.loop);
  EXPECT_EQ(o.summary_json, "/tmp/s.json");
  EXPECT_EQ(o.dds.domain_id, 27);
  EXPECT_TRUE(o.start_on_signal);
  const char* bad[] = {"mapunc-bridge", "--rate", "-1"};
  const Args bad_args(3, const_cast<char**>(bad), BridgeValueFlags(), BridgeBoolFlags());
  EXPECT_THROW(ApplyBridgeArgs(o, bad_args), ArgError);
}

std::string RepoConfigText() {
  std::ifstream in(std::string(MAPUNC_SOURCE_DIR) + "/configs/bridge.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The repo config with each `from` replaced by its `to` must be refused with
// an error naming `key`.
void ExpectRefusedNaming(const std::vector<std::pair<std::string, std::string>>& edits,
                         const std::string& key) {
  std::string t = RepoConfigText();
  for (const auto& [from, to] : edits) {
    const size_t at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
  }
  ConfigReader cfg = ConfigReader::FromString(t, "test.yaml");
  try {
    ParseBridgeOptions(cfg);
    FAIL() << "accepted; expected an error naming " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(BridgeOptions, UnknownAndMissingKeysStop) {
  ConfigReader cfg = ConfigReader::FromString(RepoConfigText() + "\nextra_key: 1\n", "test.yaml");
  EXPECT_THROW(ParseBridgeOptions(cfg), ConfigError);
  ExpectRefusedNaming({{"  rate: 1.0", "  rate: -3.0"}}, "bridge.rate");
  ExpectRefusedNaming({{"rig_period_s: 1.0", "rig_period_s: -1"}}, "bridge.rig_period_s");
}

TEST(BridgeOptions, GroundTruthMapCannotAnswerItsOwnLockstep) {
  ExpectRefusedNaming({{"map_source: none", "map_source: ground_truth"},
                       {"topic: mapunc/predictions", "topic: mapunc/map"}},
                      "bridge.lockstep.topic");
}

TEST(ImageLoader, DetectsMissingTruncatedAndOversizedFiles) {
  const std::string dir = FreshDir("images");
  const std::string root = FreshDir("images-fixture");
  testing::WriteNuScenesFixture(root);
  const auto drive = drive::NuScenesDrive::Load(root, "v1.0-fixture");
  const std::string good = drive.scenes()[0].camera_frames[0].image_path;
  std::vector<uint8_t> buf;
  ImageResult r = ReadImageFile(good, "jpg", 4320000, buf);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(buf.size(), fs::file_size(good));
  std::vector<uint8_t> bgr;
  r = DecodeToBgr8(buf, good, 160, 90, 4320000, bgr);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(bgr.size(), 160u * 90u * 3u);
  r = DecodeToBgr8(buf, good, 1600, 900, 4320000, bgr);
  EXPECT_EQ(r.status, ImageStatus::kWrongSize);

  const std::string cut = dir + "/cut.jpg";
  std::ofstream(cut, std::ios::binary)
      .write(reinterpret_cast<const char*>(buf.data()), buf.size() / 2);
  r = ReadImageFile(cut, "jpg", 4320000, buf);
  EXPECT_EQ(r.status, ImageStatus::kCorrupt);
  EXPECT_NE(r.message.find(cut), std::string::npos);
  r = ReadImageFile(dir + "/nope.jpg", "jpg", 4320000, buf);
  EXPECT_EQ(r.status, ImageStatus::kMissing);
  r = ReadImageFile(good, "jpg", 100, buf);
  EXPECT_EQ(r.status, ImageStatus::kTooLarge);
}

TEST(ReplayRunner, PublishesEveryFrameAndTickOfTheTables) {
  const std::string root = FreshDir("runner");
  testing::WriteNuScenesFixture(root);
  const auto drive = drive::NuScenesDrive::Load(root, "v1.0-fixture");
  BridgeOptions o = RepoOptions();
  o.rate = 0.0;
  o.map_source = MapSource::kGroundTruth;
  o.rig_period_s = 0.0;  // once: the one scene has one rig
  RecordingSink sink;
  ReplayRunner runner(o, drive, sink, NoSleep, [] { return false; });
  const ReplaySummary sum = runner.Run();
  const drive::SceneInfo& s = drive.scenes()[0];
  const drive::TrackResampler r(s);
  EXPECT_EQ(sum.skipped(), 0u);
  std::map<std::string, size_t> images;
  std::vector<int64_t> ego, tracks, maps;
  int rigs = 0;
  for (const Recorded& e : sink.events) {
    if (e.kind == Recorded::kImage) ++images[e.channel];
    if (e.kind == Recorded::kEgo) ego.push_back(e.stamp_ns);
    if (e.kind == Recorded::kTracks) tracks.push_back(e.stamp_ns);
    if (e.kind == Recorded::kMap) {
      maps.push_back(e.stamp_ns);
      EXPECT_GT(e.size, 0u);  // the straight road is in range all along
    }
    if (e.kind == Recorded::kRig) {
      ++rigs;
      EXPECT_EQ(e.channel, "6");
    }
  }
  EXPECT_EQ(rigs, 1);
  EXPECT_EQ(ego, r.TickStamps());
  EXPECT_EQ(tracks, r.TickStamps());
  EXPECT_EQ(maps, r.TickStamps());
  for (int c = 0; c < 6; ++c) {
    EXPECT_EQ(images[kCameraChannels[c]], s.FramesOfCamera(c).size());
    EXPECT_EQ(sum.Messages(std::string("mapunc/camera/") + kCameraChannels[c] + "/image"),
              s.FramesOfCamera(c).size());
  }
  EXPECT_EQ(sum.Messages("mapunc/ego_state"), r.TickStamps().size());
  EXPECT_EQ(sum.Messages("mapunc/map"), r.TickStamps().size());
  EXPECT_NEAR(sum.sim_seconds(), s.duration_s(), 1e-9);
  // Images and ticks went out in recorded-time order.
  for (size_t i = 1; i < sink.events.size(); ++i)
    EXPECT_LE(sink.events[i - 1].stamp_ns, sink.events[i].stamp_ns);
  // The summary JSON has the promised keys.
  const auto j = nlohmann::json::parse(sum.ToJson());
  EXPECT_TRUE(j.contains("realtime_factor"));
  EXPECT_EQ(j["skipped"].get<int>(), 0);
  EXPECT_EQ(j["messages"]["mapunc/tracks"].get<size_t>(), r.TickStamps().size());
}

TEST(ReplayRunner, ReSendsTheRigEveryPeriodBeforeTheTickThatFallsDue) {
  const std::string root = FreshDir("rig_period");
  testing::WriteNuScenesFixture(root);
  const auto drive = drive::NuScenesDrive::Load(root, "v1.0-fixture");
  BridgeOptions o = RepoOptions();
  o.rate = 0.0;
  o.rig_period_s = 0.5;
  RecordingSink sink;
  ReplayRunner runner(o, drive, sink, NoSleep, [] { return false; });
  const ReplaySummary sum = runner.Run();
  // Expected: at the scene's start, then at the first tick at least 0.5 s
  // after the previous rig, each time just before that tick's ego state.
  const std::vector<int64_t> ticks = drive::TrackResampler(drive.scenes()[0]).TickStamps();
  std::vector<int64_t> rigs, expected;
  for (size_t i = 0; i < sink.events.size(); ++i) {
    const Recorded& e = sink.events[i];
    if (e.kind != Recorded::kRig) continue;
    EXPECT_EQ(e.channel, "6");
    rigs.push_back(e.stamp_ns);
    if (rigs.size() > 1) {
      ASSERT_LT(i + 1, sink.events.size());
      EXPECT_EQ(sink.events[i + 1].kind, Recorded::kEgo);
      EXPECT_EQ(sink.events[i + 1].stamp_ns, e.stamp_ns);
    }
  }
  ASSERT_FALSE(rigs.empty());
  expected.push_back(rigs.front());
  for (int64_t t : ticks)
    if (t - expected.back() >= 500000000) expected.push_back(t);
  EXPECT_GE(expected.size(), 3u);  // the fixture scene is long enough to show the period
  EXPECT_EQ(rigs, expected);
  EXPECT_EQ(sum.Messages("mapunc/camera_rig"), expected.size());
}

TEST(ReplayRunner, SurvivesMissingAndTruncatedImages) {
  const std::string root = FreshDir("broken");
  testing::WriteNuScenesFixture(root);
  auto drive = drive::NuScenesDrive::Load(root, "v1.0-fixture");
  const drive::SceneInfo& s = drive.scenes()[0];
  const std::string cut = s.camera_frames[s.FramesOfCamera(0)[3]].image_path;
  const std::string gone = s.camera_frames[s.FramesOfCamera(2)[5]].image_path;
  const auto size = fs::file_size(cut);
  fs::resize_file(cut, size / 2);
  fs::remove(gone);
  BridgeOptions o = RepoOptions();
  o.rate = 0.0;
  RecordingSink sink;
  ReplayRunner runner(o, drive, sink, NoSleep, [] { return false; });
  const ReplaySummary sum = runner.Run();
  EXPECT_EQ(sum.skipped(), 2u);
  EXPECT_EQ(sum.Messages("mapunc/camera/CAM_FRONT/image"), s.FramesOfCamera(0).size() - 1);
  EXPECT_EQ(sum.Messages("mapunc/camera/CAM_FRONT_LEFT/image"), s.FramesOfCamera(2).size() - 1);
  EXPECT_EQ(sum.Messages("mapunc/camera/CAM_BACK/image"), s.FramesOfCamera(3).size());
  const auto j = nlohmann::json::parse(sum.ToJson());
  EXPECT_EQ(j["skipped_by_reason"]["image_corrupt"].get<int>(), 1);
  EXPECT_EQ(j["skipped_by_reason"]["image_missing"].get<int>(), 1);
  // Frames after the bad ones were still published.
  EXPECT_EQ(sum.Messages("mapunc/tracks"), drive::TrackResampler(s).TickStamps().size());
}

TEST(ReplayRunner, LockstepWaitsAfterEveryTickAndCountsTimeouts) {
  const std::string root = FreshDir("lockstep");
  testing::WriteNuScenesFixture(root);
  const auto drive = drive::NuScenesDrive::Load(root, "v1.0-fixture");
  BridgeOptions o = RepoOptions();
  o.rate = 0.0;
  o.lockstep.enabled = true;
  RecordingSink sink;
  sink.answer = false;
  ReplayRunner runner(o, drive, sink, NoSleep, [] { return false; });
  const ReplaySummary sum = runner.Run();
  const size_t ticks = drive::TrackResampler(drive.scenes()[0]).TickStamps().size();
  EXPECT_EQ(static_cast<size_t>(sink.waits), ticks);
  EXPECT_EQ(sum.lockstep_timeouts(), ticks);
  EXPECT_EQ(sum.lockstep_answers(), 0u);
}

TEST(ReplayRunner, LoopKeepsStampsIncreasingAndStopEnds) {
  const std::string root = FreshDir("loop");
  testing::WriteNuScenesFixture(root);
  const auto drive = drive::NuScenesDrive::Load(root, "v1.0-fixture");
  BridgeOptions o = RepoOptions();
  o.rate = 0.0;
  o.loop = true;
  RecordingSink sink;
  int polls = 0;
  const size_t per_pass = drive.scenes()[0].camera_frames.size();
  // Stop after a bit more than two passes' worth of images.
  ReplayRunner runner(o, drive, sink, NoSleep,
                      [&] { return ++polls > static_cast<int>(2 * per_pass + 100); });
  const ReplaySummary sum = runner.Run();
  int64_t prev = 0;
  size_t images = 0;
  for (const Recorded& e : sink.events) {
    if (e.kind == Recorded::kRig) continue;
    EXPECT_GE(e.stamp_ns, prev);
    prev = e.stamp_ns;
    images += e.kind == Recorded::kImage;
  }
  EXPECT_GT(images, 2 * per_pass);
  EXPECT_GT(sum.sim_seconds(), 2 * drive.scenes()[0].duration_s());
}

}  // namespace
}  // namespace mapunc::bridge
