// The soak's statistics on made-up records: gaps per writer (a restart is
// no loss), the minute windows, lost counted inside and outside the fault
// windows, and the RSS growth fitted within each process lifetime.
#include "run/soak_stats.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "run/proc_sampler.hpp"

namespace mapunc::run {
namespace {

TEST(SoakStats, GapsAreCountedPerWriterAndARestartedWriterIsNoLoss) {
  SeqTracker t;
  EXPECT_EQ(t.Gap("mapper", 5), 0u);  // the first seen: nothing known before it
  EXPECT_EQ(t.Gap("mapper", 6), 0u);
  EXPECT_EQ(t.Gap("mapper", 9), 2u);
  EXPECT_EQ(t.Gap("predictor", 1), 0u);
  EXPECT_EQ(t.Gap("predictor", 2), 0u);
  EXPECT_EQ(t.Gap("mapper", 1), 0u);  // a new process starts at 1
  EXPECT_EQ(t.Gap("mapper", 3), 1u);
  EXPECT_EQ(t.Gap("mapper", 3), 0u);  // a repeat
}

TEST(SoakStats, FullMinutesAreTheWindowsAndAShortSoakIsOne) {
  const auto w = MinuteWindows(150);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_DOUBLE_EQ(w[1].from_s, 60);
  EXPECT_DOUBLE_EQ(w[1].to_s, 120);
  const auto s = MinuteWindows(40);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s[0].to_s, 40);
  EXPECT_TRUE(s[0].Contains(0));
  EXPECT_FALSE(s[0].Contains(40));
}

TEST(SoakStats, AFaultWindowRunsFromItsStartToTheAllowanceAfterItsEnd) {
  std::vector<FaultRecord> f = {
      {"kill", "mapper", 10.0, 12.0}, {"stop", "bridge", 30.0, {}}, {"corrupt", "images", {}, {}}};
  const auto w = FaultWindows(f, 100);
  ASSERT_EQ(w.size(), 2u);  // the fault never begun has no window
  EXPECT_TRUE(InAny(w, 10.0));
  EXPECT_TRUE(InAny(w, 13.9));
  EXPECT_FALSE(InAny(w, 14.0));
  EXPECT_FALSE(InAny(w, 9.99));
  EXPECT_TRUE(InAny(w, 99.0));  // not ended: up to the end of the soak
}

TEST(SoakStats, GrowthIsTheSlopeWithinEachLifetimeAfterItsFirstMinute) {
  std::vector<ProcessSample> s;
  // 100 MB + 2 MB/h over 20 min, restarted at 600 s at 50 MB with the same
  // growth, and a warm-up in each first minute that must not count.
  for (int t = 0; t < 1200; ++t) {
    ProcessSample p;
    p.t_s = t;
    p.incarnation = t < 600 ? 0 : 1;
    const double base = p.incarnation == 0 ? 100.0 : 50.0;
    const double age = p.incarnation == 0 ? t : t - 600;
    p.rss_mb = base + 2.0 * t / 3600.0 + (age < 60 ? -40.0 + age : 0.0);
    s.push_back(p);
  }
  EXPECT_NEAR(GrowthMbPerHour(s, 60.0), 2.0, 1e-6);
  // Without the restart's own intercept the drop of 50 MB would read as shrinking.
  EXPECT_TRUE(std::isnan(GrowthMbPerHour({}, 60.0)));
  EXPECT_TRUE(std::isnan(GrowthMbPerHour({s[100]}, 60.0)));
}

TEST(ProcSampler, ParsesStatAndStatusTextAsTheKernelWritesIt) {
  const std::string stat =
      "4242 (mapunc (mapper) x) S 1 4242 4242 0 -1 4194560 2571 0 0 0 1234 567 0 0 20 0 9 0 "
      "100 200000000 30000 18446744073709551615";
  EXPECT_EQ(ParseStatCpuTicks(stat), 1234u + 567u);
  EXPECT_FALSE(ParseStatCpuTicks("garbage"));
  EXPECT_FALSE(ParseStatCpuTicks("1 (x) S 1 2"));
  const std::string status = "Name:\tmapunc-mapper\nVmRSS:\t  123456 kB\nThreads:\t9\n";
  EXPECT_EQ(ParseStatusField(status, "VmRSS"), 123456.0);
  EXPECT_EQ(ParseStatusField(status, "Threads"), 9.0);
  EXPECT_FALSE(ParseStatusField(status, "VmSwap"));
  EXPECT_DOUBLE_EQ(CpuPercent(100, 100, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(CpuPercent(200, 100, 1.0), 0.0);  // a restarted process: no negative share
}

TEST(ProcSampler, ReadsThisProcess) {
  const auto u = ReadProcUsage(::getpid());
  ASSERT_TRUE(u);
  EXPECT_GT(u->rss_mb, 1.0);
  EXPECT_GE(u->threads, 1);
  EXPECT_GE(u->open_files, 3);  // stdin, stdout, stderr at least
  EXPECT_FALSE(ReadProcUsage(-5));
}

}  // namespace
}  // namespace mapunc::run
