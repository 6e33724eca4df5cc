// Recordings third-party tools decode, end to end: `mapunc run` on a short
// generated drive writes recording.mcap beside recording.db3; Foxglove's own
// libraries (node, tests/recording/node/decode_mcap.js) decode every message
// of every topic, the per-type checks hold (finite vertices, six modes per
// agent, ...) and what they decode matches what mapunc reads from the bag;
// `mapunc bag info` reports both files alike; `mapunc bag play` of the MCAP
// file feeds a fresh mapunc-predictor, which publishes one prediction per
// recorded tracks message, in order. The run (domain 180) is made once by a
// ctest fixture (make_run_recording.sh); the replay uses domain 181.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "dds/bag_io.hpp"
#include "dds/participant.hpp"
#include "dds/topic_registry.hpp"
#include "recording/bag.hpp"
#include "run/child_process.hpp"
#include "tests/support/localhost_dds.hpp"
#include "tests/support/node_script.hpp"

namespace mapunc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kBin = MAPUNC_BIN_DIR;
constexpr int kPlayDomain = 181;

// stdout of a shell command.
std::string Capture(const std::string& cmd, int* rc) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) out.append(buf, n);
  const int status = ::pclose(p);
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

// The run the bag.mapunc_run_recording fixture made (make_run_recording.sh).
class BagPipelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(Mcap()) && fs::exists(Db3()))
        << "no recording in " << run_ << ": the ctest fixture bag.mapunc_run_recording makes it "
        << "(see " << kRoot << "/run.log)";
    root_ = ::testing::TempDir() + "/mapunc_bag_test_" + std::to_string(::getpid());
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  static std::string Db3() { return run_ + "/recording.db3"; }
  static std::string Mcap() { return run_ + "/recording.mcap"; }
  static inline const std::string kRoot = MAPUNC_BAG_RUN_DIR;
  static inline const std::string run_ = kRoot + "/run";
  std::string root_;  // this test's own files (logs)
};

// Header stamps of every sample of `topic` in the bag, decoded by mapunc, sorted.
template <class T>
std::vector<std::string> BagStamps(const BagReader& bag, const std::string& topic) {
  std::vector<std::string> out;
  for (const T& s : dds::ReadSamples<T>(bag, topic))
    out.push_back(std::to_string(const_cast<T&>(s).header().stamp_ns()));
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> Sorted(const json& a) {
  std::vector<std::string> v = a.get<std::vector<std::string>>();
  std::sort(v.begin(), v.end());
  return v;
}

TEST_F(BagPipelineTest, EveryTopicOfARunRecordingDecodesWithFoxglovesLibraries) {
  const auto r = testing::RunNode(testing::NodeScript("decode_mcap.js"), {Mcap(), "--modes", "6"});
  ASSERT_EQ(r.exit_code, 0) << r.err.substr(0, 4000);
  const json d = json::parse(r.out);

  BagReader bag(Db3());
  const std::vector<std::string> recorded = {dds::kMapTopic, dds::kPredictionsTopic,
                                             dds::kHealthTopic, dds::kTracksTopic,
                                             dds::kEgoStateTopic};
  ASSERT_EQ(d["topics"].size(), recorded.size()) << r.out.substr(0, 2000);
  std::map<std::string, json> by_topic;
  for (const auto& t : d["topics"]) by_topic[t["topic"]] = t;
  for (const auto& topic : recorded) {
    ASSERT_TRUE(by_topic.count(topic)) << topic;
    const json& t = by_topic[topic];
    EXPECT_GT(t["count"].get<int64_t>(), 0) << topic;
    EXPECT_EQ(t["count"].get<int64_t>(), bag.Count(topic)) << topic;
    EXPECT_EQ(t["type"], dds::FindTopic(topic).type_name);
    EXPECT_EQ(t["metadata"]["qos_profile"], dds::FindTopic(topic).qos_profile);
  }
  // The same samples as mapunc reads from the bag: stamps and sizes.
  EXPECT_EQ(Sorted(by_topic[dds::kMapTopic]["stamps"]),
            BagStamps<msg::ProbVectorMap>(bag, dds::kMapTopic));
  EXPECT_EQ(Sorted(by_topic[dds::kPredictionsTopic]["stamps"]),
            BagStamps<msg::PredictedTrajectories>(bag, dds::kPredictionsTopic));
  EXPECT_EQ(Sorted(by_topic[dds::kTracksTopic]["stamps"]),
            BagStamps<msg::TrackedObjects>(bag, dds::kTracksTopic));
  EXPECT_EQ(Sorted(by_topic[dds::kEgoStateTopic]["stamps"]),
            BagStamps<msg::EgoState>(bag, dds::kEgoStateTopic));
  EXPECT_EQ(Sorted(by_topic[dds::kHealthTopic]["stamps"]),
            BagStamps<msg::ServiceHealth>(bag, dds::kHealthTopic));

  int64_t elements = 0, vertices = 0, agents = 0, modes = 0, objects = 0;
  for (auto& m : dds::ReadSamples<msg::ProbVectorMap>(bag, dds::kMapTopic)) {
    elements += m.elements().size();
    for (auto& e : m.elements()) vertices += e.vertices().size();
  }
  for (auto& p : dds::ReadSamples<msg::PredictedTrajectories>(bag, dds::kPredictionsTopic)) {
    agents += p.agents().size();
    for (auto& a : p.agents()) modes += a.modes().size();
  }
  for (auto& t : dds::ReadSamples<msg::TrackedObjects>(bag, dds::kTracksTopic))
    objects += t.objects().size();
  EXPECT_GT(vertices, 0);
  EXPECT_GT(agents, 0);
  EXPECT_EQ(by_topic[dds::kMapTopic]["totals"]["elements"], elements);
  EXPECT_EQ(by_topic[dds::kMapTopic]["totals"]["vertices"], vertices);
  EXPECT_EQ(by_topic[dds::kPredictionsTopic]["totals"]["agents"], agents);
  EXPECT_EQ(by_topic[dds::kPredictionsTopic]["totals"]["modes"], modes);
  EXPECT_EQ(modes, 6 * agents);
  EXPECT_EQ(by_topic[dds::kTracksTopic]["totals"]["objects"], objects);
}

TEST_F(BagPipelineTest, BagInfoReportsBothFormatsAlike) {
  int rc_db3 = -1, rc_mcap = -1;
  const json db3 = json::parse(Capture(kBin + "/mapunc bag info --json " + Db3(), &rc_db3));
  const json mcap = json::parse(Capture(kBin + "/mapunc bag info --json " + Mcap(), &rc_mcap));
  ASSERT_EQ(rc_db3, 0);
  ASSERT_EQ(rc_mcap, 0);
  EXPECT_EQ(db3["format"], "sqlite3 bag");
  EXPECT_EQ(mcap["format"], "mcap");
  EXPECT_TRUE(mcap["complete"].get<bool>());
  EXPECT_EQ(db3["messages"], mcap["messages"]);
  EXPECT_EQ(db3["start_ns"], mcap["start_ns"]);
  EXPECT_EQ(db3["end_ns"], mcap["end_ns"]);
  EXPECT_GT(mcap["duration_s"].get<double>(), 3.0);
  ASSERT_EQ(db3["topics"].size(), mcap["topics"].size());
  for (size_t i = 0; i < db3["topics"].size(); ++i) {
    EXPECT_EQ(db3["topics"][i]["name"], mcap["topics"][i]["name"]);
    EXPECT_EQ(db3["topics"][i]["type"], mcap["topics"][i]["type"]);
    EXPECT_EQ(db3["topics"][i]["messages"], mcap["topics"][i]["messages"]);
    EXPECT_EQ(mcap["topics"][i]["schema_encoding"], "omgidl");
    EXPECT_NE(mcap["topics"][i]["qos"].get<std::string>().find("reliable"), std::string::npos);
  }
  int rc = -1;
  Capture(kBin + "/mapunc bag info " + kRoot + "/run.log 2>/dev/null", &rc);
  EXPECT_NE(rc, 0) << "a log file is not a recording";
}

TEST_F(BagPipelineTest, PlayedRecordingFeedsAFreshPredictorOnePredictionPerTracksMessage) {
  dds::Participant participant(testing::LocalhostDds(kPlayDomain), "bag_play_test");
  auto predictions =
      participant.CreateReader<msg::PredictedTrajectories>(dds::kPredictionsTopic, nullptr, 4096);
  run::ChildProcess predictor("predictor",
                              {kBin + "/mapunc-predictor", "--config",
                               std::string(MAPUNC_SOURCE_DIR) + "/configs/predictor.yaml",
                               "--domain-id", std::to_string(kPlayDomain)},
                              root_ + "/predictor.log");
  ASSERT_TRUE(predictions->WaitForMatch(1, std::chrono::seconds(60)))
      << "the predictor's writer never matched; see " << root_ << "/predictor.log";

  run::ChildProcess play("play",
                         {kBin + "/mapunc", "bag", "play", Mcap(), "--topics",
                          "/mapunc/map,mapunc/tracks,mapunc/ego_state", "--domain-id",
                          std::to_string(kPlayDomain), "--wait-for-subscribers-s", "30"},
                         root_ + "/play.log");
  const auto status = play.WaitFor(std::chrono::seconds(180));
  ASSERT_TRUE(status.has_value()) << "bag play did not finish; see " << root_ << "/play.log";
  EXPECT_TRUE(status->Success()) << status->Describe() << "; see " << root_ << "/play.log";

  std::vector<dds::Received<msg::PredictedTrajectories>> got;
  const auto quiet_until = [&] {
    return std::chrono::steady_clock::now() + std::chrono::seconds(2);
  };
  for (auto end = quiet_until(); std::chrono::steady_clock::now() < end;) {
    if (auto r = predictions->TakeReceived()) {
      got.push_back(std::move(*r));
      end = quiet_until();
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  predictor.Stop();

  BagReader bag(Db3());
  std::vector<int64_t> tracks_stamps;
  for (auto& t : dds::ReadSamples<msg::TrackedObjects>(bag, dds::kTracksTopic))
    tracks_stamps.push_back(t.header().stamp_ns());
  const int64_t n = static_cast<int64_t>(got.size());
  // One prediction per tracks message (the predictor's contract); reliable
  // depth-1 tracks may lose at most a couple to a newer sample on a loaded machine.
  EXPECT_LE(n, static_cast<int64_t>(tracks_stamps.size()));
  EXPECT_GE(n + 2, static_cast<int64_t>(tracks_stamps.size()))
      << n << " predictions for " << tracks_stamps.size() << " tracks messages";
  ASSERT_GE(n, 10);
  int64_t max_stamp_gap = 0, with_map = 0;
  for (int64_t i = 0; i < n; ++i) {
    auto& p = got[i].sample;
    EXPECT_EQ(p.header().seq(), static_cast<uint32_t>(i + 1)) << "a prediction went missing";
    // Each prediction is made for a recorded tracks message, in order.
    EXPECT_NE(std::find(tracks_stamps.begin(), tracks_stamps.end(), p.header().stamp_ns()),
              tracks_stamps.end());
    if (i > 0)
      max_stamp_gap =
          std::max(max_stamp_gap, p.header().stamp_ns() - got[i - 1].sample.header().stamp_ns());
    with_map += p.map_used();
    for (auto& a : p.agents()) EXPECT_EQ(a.modes().size(), 6u);
  }
  EXPECT_GT(max_stamp_gap, 0);
  EXPECT_LE(max_stamp_gap, 200'000'000) << "a gap in the stream of predictions (recorded time)";
  // The live run made its first predictions before the first map too (the
  // mapper's start); the replay uses the map as often.
  int64_t live_with_map = 0;
  for (auto& p : dds::ReadSamples<msg::PredictedTrajectories>(bag, dds::kPredictionsTopic))
    live_with_map += p.map_used();
  EXPECT_GE(with_map + 2, live_with_map) << "predictions made without the played map";
  EXPECT_GT(with_map, n / 2);

  const double span_s = (got.back().receive_mono_ns - got.front().receive_mono_ns) / 1e9;
  const double hz = span_s > 0 ? (n - 1) / span_s : 0.0;
  std::printf(
      "bag play -> fresh predictor: %lld predictions for %zu tracks messages, %.2f Hz "
      "(wall clock), %lld with the map (live run: %lld)\n",
      static_cast<long long>(n), tracks_stamps.size(), hz, static_cast<long long>(with_map),
      static_cast<long long>(live_with_map));
  RecordProperty("predictions_hz", std::to_string(hz));
}

}  // namespace
}  // namespace mapunc
