// The bridge's faults on request: the control file read strictly, replaced
// while the replay goes on, and the faulting sink applying it to what passes
// through (cameras dropped, tracks made bad, every stamp shifted) and
// restoring the stream exactly when the fault is off.
#include "bridge/faulting_sink.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <thread>

#include "bridge/fault_control.hpp"
#include "dds/adapters.hpp"
#include "dds/bad_samples.hpp"
#include "tests/common/scratch_dir.hpp"

namespace mapunc::bridge {
namespace {

// What reached the sink behind the faulting one.
class StampSink : public ReplaySink {
 public:
  std::vector<int64_t> rig, images, ego, tracks;
  TrackedObjects last_tracks;
  bool PublishRig(const std::vector<CameraCalibration>&, int64_t s) override {
    rig.push_back(s);
    return true;
  }
  ImageResult PublishImage(const drive::CameraFrame&, int64_t s) override {
    images.push_back(s);
    return {};
  }
  bool PublishEgo(const EgoState& e) override {
    ego.push_back(e.stamp_ns);
    return true;
  }
  bool PublishTracks(const TrackedObjects& t) override {
    tracks.push_back(t.stamp_ns);
    last_tracks = t;
    return true;
  }
  bool PublishMap(const VectorMap&) override { return true; }
  bool WaitForAnswer(int64_t, int64_t, std::chrono::nanoseconds) override { return true; }
};

// Past FaultControl's re-read interval, so the next call sees the new file.
void LetTheControlLook() { std::this_thread::sleep_for(std::chrono::milliseconds(30)); }

drive::CameraFrame Frame(int camera) {
  drive::CameraFrame f;
  f.camera_index = camera;
  f.channel = kCameraChannels[camera];
  return f;
}

TEST(FaultControl, WrittenFaultsReadBackAndAMissingFileMeansNone) {
  const std::string path = mapunc::testing::FreshScratchDir("faults-rt").string() + "/f.yaml";
  FaultControl control(path);
  EXPECT_TRUE(control.Current().drop_cameras.empty());
  EXPECT_EQ(control.Current().corrupt_images, "none");
  BridgeFaults f = NoBridgeFaults();
  f.drop_cameras = {"CAM_BACK", "CAM_FRONT"};
  f.corrupt_images = "truncated";
  f.corrupt_tracks = "nan_position";
  f.stamp_offset_s = -12.5;
  ASSERT_TRUE(WriteBridgeFaults(path, f));
  LetTheControlLook();
  const BridgeFaults& r = control.Current();
  EXPECT_EQ(r.drop_cameras, f.drop_cameras);
  EXPECT_EQ(r.corrupt_images, "truncated");
  EXPECT_EQ(r.corrupt_tracks, "nan_position");
  EXPECT_DOUBLE_EQ(r.stamp_offset_s, -12.5);
  EXPECT_TRUE(control.Dropped(3));   // CAM_BACK
  EXPECT_FALSE(control.Dropped(1));  // CAM_FRONT_RIGHT
}

TEST(FaultControl, ABadFileNamesItsKeyAndKeepsThePreviousFaults) {
  auto parse = [](const std::string& text) {
    ConfigReader r = ConfigReader::FromString(text, "ctl.yaml");
    return ParseBridgeFaults(r);
  };
  const std::string good =
      "drop_cameras: []\ncorrupt_images: none\ncorrupt_tracks: none\nstamp_offset_s: 0\n";
  EXPECT_NO_THROW(parse(good));
  try {
    parse(
        "drop_cameras: [CAM_TOP]\ncorrupt_images: none\ncorrupt_tracks: none\n"
        "stamp_offset_s: 0\n");
    FAIL() << "an unknown camera was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ctl.yaml: drop_cameras"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("CAM_TOP"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse(good + "extra: 1\n"), ConfigError);
  EXPECT_THROW(parse("drop_cameras: []\ncorrupt_images: bad\ncorrupt_tracks: none\n"
                     "stamp_offset_s: 0\n"),
               ConfigError);

  const std::string path = mapunc::testing::FreshScratchDir("faults-bad").string() + "/f.yaml";
  BridgeFaults f = NoBridgeFaults();
  f.corrupt_tracks = "inf_velocity";
  ASSERT_TRUE(WriteBridgeFaults(path, f));
  FaultControl control(path);
  EXPECT_EQ(control.Current().corrupt_tracks, "inf_velocity");
  LetTheControlLook();
  std::ofstream(path) << "corrupt_tracks: [\n";
  EXPECT_EQ(control.Current().corrupt_tracks, "inf_velocity");
}

TEST(FaultingSink, PassesEverythingThroughWithoutAControlFile) {
  StampSink inner;
  FaultControl control("");
  FaultingSink sink(inner, control);
  EXPECT_TRUE(sink.PublishImage(Frame(0), 100).ok());
  TrackedObjects t;
  t.stamp_ns = 200;
  t.agents.resize(2);
  t.agents[0].x_m = 4.0;
  EXPECT_TRUE(sink.PublishTracks(t));
  EXPECT_EQ(inner.images, std::vector<int64_t>{100});
  EXPECT_EQ(inner.tracks, std::vector<int64_t>{200});
  EXPECT_EQ(inner.last_tracks.agents[0].x_m, 4.0);
  std::vector<uint8_t> jpeg = {0xFF, 0xD8, 1, 2, 3, 4, 0xFF, 0xD9};
  const auto before = jpeg;
  sink.TamperImage(jpeg);
  EXPECT_EQ(jpeg, before);
  msg::TrackedObjects wire;
  wire.objects().resize(2);
  wire.objects()[0].position_m().x(4.0);
  sink.TamperTracks(wire);
  EXPECT_EQ(wire.objects().size(), 2u);
  EXPECT_EQ(wire.objects()[0].position_m().x(), 4.0);
}

TEST(FaultingSink, AppliesTheFaultsWhileOnAndRestoresTheStreamAfter) {
  const std::string path = mapunc::testing::FreshScratchDir("faults-sink").string() + "/f.yaml";
  StampSink inner;
  FaultControl control(path);
  FaultingSink sink(inner, control);
  BridgeFaults f = NoBridgeFaults();
  f.drop_cameras = {"CAM_FRONT"};
  f.corrupt_tracks = "nan_position";
  f.corrupt_images = "not_jpeg";
  f.stamp_offset_s = 3600;
  ASSERT_TRUE(WriteBridgeFaults(path, f));
  const int64_t hour = 3600'000'000'000LL;

  EXPECT_TRUE(sink.PublishImage(Frame(0), 100).ok());  // dropped, not an error
  EXPECT_TRUE(sink.PublishImage(Frame(1), 110).ok());
  EgoState e;
  e.stamp_ns = 120;
  EXPECT_TRUE(sink.PublishEgo(e));
  TrackedObjects t;
  t.stamp_ns = 130;
  t.agents.resize(3);
  EXPECT_TRUE(sink.PublishTracks(t));
  EXPECT_TRUE(sink.PublishRig({}, 140));
  std::vector<uint8_t> jpeg = {0xFF, 0xD8, 1, 2, 3, 4, 0xFF, 0xD9};
  sink.TamperImage(jpeg);
  EXPECT_NE(jpeg[0], 0xFF);

  EXPECT_EQ(sink.images_dropped(), 1u);
  EXPECT_EQ(inner.images, std::vector<int64_t>{110 + hour});
  EXPECT_EQ(inner.ego, std::vector<int64_t>{120 + hour});
  EXPECT_EQ(inner.tracks, std::vector<int64_t>{130 + hour});
  EXPECT_EQ(inner.rig, std::vector<int64_t>{140 + hour});
  // The tracks themselves pass unchanged: the DDS sink's contract check would
  // refuse NaN ones, so they are spoilt on the wire message after it.
  EXPECT_EQ(inner.last_tracks.agents[0].x_m, 0.0);
  msg::TrackedObjects wire;
  wire.objects().resize(3);
  sink.TamperTracks(wire);
  for (const auto& o : wire.objects()) EXPECT_TRUE(std::isnan(o.position_m().x()));

  ASSERT_TRUE(WriteBridgeFaults(path, NoBridgeFaults()));
  LetTheControlLook();
  EXPECT_TRUE(sink.PublishImage(Frame(0), 200).ok());
  EXPECT_TRUE(sink.PublishTracks(t));
  EXPECT_EQ(inner.images.back(), 200);
  EXPECT_EQ(inner.tracks.back(), 130);
  msg::TrackedObjects good;
  good.objects().resize(3);
  sink.TamperTracks(good);
  for (const auto& o : good.objects()) EXPECT_EQ(o.position_m().x(), 0.0);
}

TEST(FaultingSink, EachTracksCaseSpoilsEveryObjectOfTheWireMessage) {
  msg::TrackedObjects t;
  t.objects().resize(3);
  dds::MakeBadTracks(BadTracksCase::kNanPosition, &t);
  for (const auto& o : t.objects()) EXPECT_TRUE(std::isnan(o.position_m().x()));
  dds::MakeBadTracks(BadTracksCase::kInfVelocity, &t);
  for (const auto& o : t.objects()) EXPECT_TRUE(std::isinf(o.velocity_mps().x()));
  dds::MakeBadTracks(BadTracksCase::kHugePosition, &t);
  for (const auto& o : t.objects()) EXPECT_EQ(o.position_m().x(), 1e300);
  msg::TrackedObjects empty;
  dds::MakeBadTracks(BadTracksCase::kTooManyAgents, &empty);
  EXPECT_EQ(empty.objects().size(), dds::kMaxObjects);  // what the wire can carry
  EXPECT_NE(empty.objects()[0].track_id(), empty.objects()[1].track_id());
}

}  // namespace
}  // namespace mapunc::bridge
