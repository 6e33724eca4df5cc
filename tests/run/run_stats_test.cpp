#include "run/run_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mapunc::run {
namespace {

TEST(RunStatsTest, QuantilesInterpolate) {
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
  EXPECT_DOUBLE_EQ(Quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(Quantile({0.0, 10.0}, 0.99), 9.9);
  std::vector<double> v;
  for (int i = 1; i <= 101; ++i) v.push_back(i);
  const Distribution d = Summarize(v);
  EXPECT_EQ(d.count, 101);
  EXPECT_DOUBLE_EQ(d.p50, 51.0);
  EXPECT_DOUBLE_EQ(d.p99, 100.0);
  EXPECT_DOUBLE_EQ(d.max, 101.0);
  EXPECT_DOUBLE_EQ(d.mean, 51.0);
}

TEST(RunStatsTest, HealthP99LeavesOutWindowsTooShortForOne) {
  // A slow first cycle (lookup tables, first DDS write) is every early
  // window's "p99"; the steady state is what the later windows report.
  std::vector<HealthLatencyReport> reports;
  for (uint64_t cycles = 10; cycles <= 90; cycles += 10) reports.push_back({cycles, 1.0, 275.0});
  for (uint64_t cycles = 100; cycles <= 800; cycles += 10) reports.push_back({cycles, 1.5, 4.0});
  const HealthLatencySummary h = SummarizeHealthLatency(reports);
  EXPECT_EQ(h.messages, reports.size());
  EXPECT_DOUBLE_EQ(h.p99_ms, 4.0);
  EXPECT_DOUBLE_EQ(h.startup_p99_ms, 275.0);
  EXPECT_FALSE(h.p99_from_startup_only);
  EXPECT_DOUBLE_EQ(h.p50_ms, 1.5);  // the median over every report
  // A run too short for any full window still reports, and says so.
  reports.resize(5);
  const HealthLatencySummary short_run = SummarizeHealthLatency(reports);
  EXPECT_DOUBLE_EQ(short_run.p99_ms, 275.0);
  EXPECT_TRUE(short_run.p99_from_startup_only);
  EXPECT_TRUE(std::isnan(SummarizeHealthLatency({}).p99_ms));
}

TEST(RunStatsTest, RateCountsLostAndLatePerProducer) {
  std::vector<Arrival> a;
  // Producer "mapper": 10 Hz, seq 1..21 with 5 and 6 missing (a 300 ms gap: late).
  for (uint32_t s = 1; s <= 21; ++s)
    if (s != 5 && s != 6) a.push_back({static_cast<int64_t>(s) * 100'000'000, "mapper", s});
  const RateStats r = ComputeRate(a, 10.0);
  EXPECT_EQ(r.messages, 19);
  EXPECT_EQ(r.producers, 1);
  EXPECT_EQ(r.lost, 2);
  EXPECT_EQ(r.late, 1);
  EXPECT_NEAR(r.achieved_hz, 18.0 / 2.0, 1e-9);  // 19 messages over 2.0 s
  EXPECT_NEAR(r.duration_s, 2.0, 1e-9);
}

TEST(RunStatsTest, SeveralProducersAreAveragedNotSummed) {
  std::vector<Arrival> a;
  for (uint32_t s = 1; s <= 11; ++s) {
    a.push_back({static_cast<int64_t>(s) * 1'000'000'000, "bridge", s});
    a.push_back({static_cast<int64_t>(s) * 1'000'000'000 + 300'000'000, "mapper", s + 7});
  }
  const RateStats r = ComputeRate(a, 1.0);
  EXPECT_EQ(r.producers, 2);
  EXPECT_NEAR(r.achieved_hz, 1.0, 1e-9);
  EXPECT_EQ(r.lost, 0);
  EXPECT_EQ(r.late, 0);
}

TEST(RunStatsTest, EndToEndUsesTheOldestCameraImageOfTheMap) {
  LatencyInputs in;
  in.camera_publish_ns = {{1000, 5'000'000'000}, {1010, 5'010'000'000}, {2000, 6'000'000'000}};
  in.map_inputs = {{1100, {1000, 1010}}, {2100, {2000, 9999}}, {3100, {7777}}};
  in.predictions = {{5'080'000'000, 1100},   // 80 ms after camera 1000
                    {6'050'000'000, 2100},   // 50 ms (unknown camera 9999 ignored)
                    {7'000'000'000, 0},      // no map
                    {7'000'000'000, 3100},   // camera publish time unknown
                    {7'000'000'000, 4100}};  // map not recorded
  const LatencyResult r = EndToEndLatency(in);
  ASSERT_EQ(r.end_to_end_ms.size(), 2u);
  EXPECT_DOUBLE_EQ(r.end_to_end_ms[0], 80.0);
  EXPECT_DOUBLE_EQ(r.end_to_end_ms[1], 50.0);
  EXPECT_EQ(r.without_map, 1);
  EXPECT_EQ(r.untraced, 2);
}

}  // namespace
}  // namespace mapunc::run
