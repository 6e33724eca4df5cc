// The measured part of summary.json from plain data: rates against the
// registered (or the drive's camera) rate scaled by the replay speed, drops
// from the live readers, latency end to end and per service, how each
// process ended; the keys docs/pipeline.md promises.
#include "run/run_summary.hpp"

#include <gtest/gtest.h>

#include "dds/topic_registry.hpp"

namespace mapunc::run {
namespace {

using nlohmann::json;

constexpr int64_t kT0 = 1'700'000'000'000'000'000LL;
constexpr int64_t kMs = 1'000'000;

// n arrivals from one writer, `period_ns` apart.
std::vector<Arrival> Steady(int n, int64_t period_ns, const std::string& producer) {
  std::vector<Arrival> a;
  for (int i = 0; i < n; ++i)
    a.push_back({kT0 + i * period_ns, producer, static_cast<uint32_t>(i + 1)});
  return a;
}

class RunSummary : public ::testing::Test {
 protected:
  RunSummary() {
    o_.drive = "/data/drive";
    o_.version = "v1.0-mini";
    o_.domain_id = 151;
    o_.rate = 1.0;
    in_.recording = "/runs/x/recording.db3";
    in_.live = &live_;
    in_.recorded = &rec_;
  }
  json Build() { return BuildRunSummary(o_, in_); }
  RunOptions o_;
  SupervisionOutcome live_;
  RecordedTraffic rec_;
  SummaryInputs in_;
};

TEST_F(RunSummary, HoldsEveryTopLevelKeyTheDocsPromiseAndNoFailureWhenNoneHappened) {
  const json s = Build();
  for (const char* k : {"drive", "version", "domain_id", "replay", "wall_s", "interrupted",
                        "recording", "rates", "latency_ms", "bridge"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_FALSE(s.contains("failure"));
  EXPECT_EQ(s["drive"], "/data/drive");
  EXPECT_EQ(s["recording"], "/runs/x/recording.db3");
  for (const char* k : {"end_to_end", "mapper", "predictor", "bridge"})
    EXPECT_TRUE(s["latency_ms"].contains(k)) << k;
}

TEST_F(RunSummary, NamesTheFailureAndTheReplayMode) {
  live_.failed = true;
  live_.failure = "mapunc-mapper ended during start-up";
  o_.lockstep = true;
  const json s = Build();
  EXPECT_EQ(s["failure"], "mapunc-mapper ended during start-up");
  EXPECT_EQ(s["replay"], "lockstep");
  o_.lockstep = false;
  o_.rate = 2.0;
  EXPECT_EQ(Build()["replay"], 2.0);
}

TEST_F(RunSummary, ScalesTheRegisteredRateByTheReplaySpeed) {
  o_.rate = 2.0;
  rec_.arrivals[dds::kMapTopic] = Steady(41, 50 * kMs, "mapunc-mapper");
  const json r = Build()["rates"][dds::kMapTopic];
  EXPECT_DOUBLE_EQ(r["nominal_hz"].get<double>(),
                   2.0 * dds::FindTopic(dds::kMapTopic).nominal_rate_hz);
  EXPECT_NEAR(r["achieved_hz"].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(r["messages"], 41);
  EXPECT_EQ(r["lost"], 0);
}

TEST_F(RunSummary, MeasuresCamerasAgainstTheDrivesRecordedRate) {
  const std::string front = dds::CameraImageTopic("CAM_FRONT");
  in_.camera_rates[front] = 12.0;
  rec_.arrivals[front] = Steady(13, 83 * kMs, "mapunc-bridge");
  EXPECT_DOUBLE_EQ(Build()["rates"][front]["nominal_hz"].get<double>(), 12.0);
}

TEST_F(RunSummary, HasNoNominalRateFlatOutOrInLockstep) {
  rec_.arrivals[dds::kMapTopic] = Steady(10, 100 * kMs, "mapunc-mapper");
  o_.rate = 0.0;
  EXPECT_EQ(Build()["rates"][dds::kMapTopic]["nominal_hz"].get<double>(), 0.0);
  o_.rate = 1.0;
  o_.lockstep = true;
  EXPECT_EQ(Build()["rates"][dds::kMapTopic]["nominal_hz"].get<double>(), 0.0);
}

TEST_F(RunSummary, CarriesTheLiveReadersDropsPerTopicAndZeroWhereThereWereNone) {
  rec_.arrivals[dds::kMapTopic] = Steady(5, 100 * kMs, "mapunc-mapper");
  rec_.arrivals[dds::kTracksTopic] = Steady(5, 100 * kMs, "mapunc-bridge");
  live_.dropped[dds::kMapTopic] = 3;
  const json s = Build();
  EXPECT_EQ(s["rates"][dds::kMapTopic]["dropped"], 3);
  EXPECT_EQ(s["rates"][dds::kTracksTopic]["dropped"], 0);
}

TEST_F(RunSummary, MarksAProcessThatNeededSigkillAsNotClean) {
  ProcessReport mapper{"mapper", {true, 0, 0}, false, true};
  ProcessReport predictor{"predictor", {false, 0, 9}, true, true};
  live_.processes = {mapper, predictor};
  const json s = Build();
  EXPECT_TRUE(s["processes"]["mapper"]["clean"].get<bool>());
  EXPECT_EQ(s["processes"]["mapper"]["status"], "exit 0");
  EXPECT_FALSE(s["processes"]["predictor"]["clean"].get<bool>());
  EXPECT_TRUE(s["processes"]["predictor"]["killed"].get<bool>());
}

TEST_F(RunSummary, TracesEndToEndLatencyFromTheOldestCameraImageToThePrediction) {
  rec_.latency.camera_publish_ns = {{kT0, kT0 + 2 * kMs}, {kT0 + 1, kT0 + 10 * kMs}};
  rec_.latency.map_inputs[kT0 + 50 * kMs] = {kT0, kT0 + 1};
  rec_.latency.map_publish_ns[kT0 + 50 * kMs] = kT0 + 40 * kMs;
  rec_.latency.predictions = {{kT0 + 62 * kMs, kT0 + 50 * kMs}, {kT0 + 70 * kMs, 0}};
  const json e = Build()["latency_ms"]["end_to_end"];
  EXPECT_EQ(e["count"], 1);
  EXPECT_NEAR(e["p50"].get<double>(), 60.0, 1e-9);
  EXPECT_NEAR(e["camera_to_map"]["p50"].get<double>(), 38.0, 1e-9);
  EXPECT_NEAR(e["map_to_prediction"]["p50"].get<double>(), 22.0, 1e-9);
  EXPECT_NEAR(e["camera_spread"]["p50"].get<double>(), 8.0, 1e-9);
  EXPECT_EQ(e["predictions_without_map"], 1);
  EXPECT_EQ(e["untraced"], 0);
}

TEST_F(RunSummary, WritesNullForALatencyWithoutAnyValue) {
  const json e = Build()["latency_ms"]["end_to_end"];
  EXPECT_TRUE(e["p50"].is_null());
  EXPECT_TRUE(e["p99"].is_null());
  EXPECT_EQ(e["count"], 0);
}

TEST_F(RunSummary, TakesEachServicesLatencyFromItsOwnHealthReports) {
  for (uint64_t cycles = 100; cycles <= 300; cycles += 10)
    rec_.health_latency["mapunc-mapper"].push_back({cycles, 30.0, 45.0});
  rec_.health_latency["mapunc-predictor"].push_back({120, 1.5, 4.0});
  const json l = Build()["latency_ms"];
  EXPECT_DOUBLE_EQ(l["mapper"]["p50"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(l["mapper"]["p99"].get<double>(), 45.0);
  EXPECT_EQ(l["mapper"]["service"], "mapunc-mapper");
  EXPECT_EQ(l["mapper"]["health_messages"], 21);
  EXPECT_DOUBLE_EQ(l["predictor"]["p50"].get<double>(), 1.5);
  // No bridge reports: the figures are null, not zero.
  EXPECT_TRUE(l["bridge"]["p50"].is_null());
  EXPECT_EQ(l["bridge"]["health_messages"], 0);
}

TEST_F(RunSummary, ListsHealthStatesAndTheLastErrorPerService) {
  rec_.health_states["mapunc-mapper"] = {{"OK", 20}, {"DEGRADED", 2}};
  rec_.health_last_error["mapunc-mapper"] = "camera late";
  rec_.health_states["mapunc-predictor"] = {{"OK", 22}};
  const json h = Build()["health"];
  EXPECT_EQ(h["mapunc-mapper"]["states"]["DEGRADED"], 2);
  EXPECT_EQ(h["mapunc-mapper"]["last_error"], "camera late");
  EXPECT_FALSE(h["mapunc-predictor"].contains("last_error"));
}

TEST_F(RunSummary, CarriesTheBridgesOwnSummary) {
  in_.bridge_summary = {{"realtime_factor", 0.99}};
  EXPECT_DOUBLE_EQ(Build()["bridge"]["realtime_factor"].get<double>(), 0.99);
}

}  // namespace
}  // namespace mapunc::run
