// The health reporter publishes what the service tells it and what it
// measures itself: input rates, counters, latency percentiles, state.
#include "dds/health_reporter.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "dds/adapters.hpp"

namespace mapunc::dds {
namespace {

DdsOptions Domain(int id) {
  DdsOptions o = LocalDdsOptions();
  o.domain_id = id;
  o.profiles_file = std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml";
  return o;
}

TEST(HealthReporterTest, ReportCarriesRatesCountersAndPercentiles) {
  Participant participant(Domain(17), "health_test");
  HealthReporterOptions opts;
  opts.period = std::chrono::hours(1);  // no report from the thread while this test builds them
  opts.log_every = std::chrono::milliseconds(0);
  HealthReporter reporter(participant, "mapper", opts);

  std::atomic<uint64_t> received{0};
  reporter.AddInput("mapunc/ego_state", 10.0, [&] {
    EndpointStats s;
    s.received = received;
    s.deadline_misses = 4;
    s.samples_lost = 1;
    s.dropped_queue_full = 2;
    return s;
  });
  reporter.SetOutput([] {
    EndpointStats s;
    s.published = 33;
    s.deadline_misses = 5;
    return s;
  });
  for (int i = 1; i <= 100; ++i) reporter.RecordLatency(std::chrono::milliseconds(i));
  reporter.CountRejected("mapunc/ego_state", "pose_global.orientation: not a unit quaternion");
  reporter.CountRejected("mapunc/ego_state", "velocity_mps.x: is NaN");
  received = 25;

  const msg::ServiceHealth h = reporter.BuildReport();
  EXPECT_EQ(std::string(h.service().c_str()), "mapper");
  EXPECT_EQ(h.state(), msg::HEALTH_OK);
  ASSERT_EQ(h.inputs().size(), 1u);
  EXPECT_EQ(std::string(h.inputs()[0].topic().c_str()), "mapunc/ego_state");
  EXPECT_EQ(h.inputs()[0].received(), 25u);
  EXPECT_GT(h.inputs()[0].rate_hz(), 0.0f);
  EXPECT_EQ(h.inputs()[0].deadline_misses(), 4u);
  EXPECT_EQ(h.inputs()[0].samples_lost(), 3u) << "lost in DDS + dropped from a full queue";
  EXPECT_EQ(h.inputs()[0].rejected(), 2u);
  // Split by reason: "not a unit quaternion" is out of range, NaN non-finite.
  ASSERT_EQ(h.inputs()[0].rejected_by_reason().size(), 2u);
  EXPECT_EQ(std::string(h.inputs()[0].rejected_by_reason()[0].reason().c_str()), "non_finite");
  EXPECT_EQ(h.inputs()[0].rejected_by_reason()[0].count(), 1u);
  EXPECT_EQ(std::string(h.inputs()[0].rejected_by_reason()[1].reason().c_str()), "out_of_range");
  EXPECT_EQ(h.inputs()[0].rejected_by_reason()[1].count(), 1u);
  EXPECT_EQ(h.outputs_published(), 33u);
  EXPECT_EQ(h.deadline_misses(), 5u);
  EXPECT_NEAR(h.latency_p50_ms(), 50.5, 1.0);
  EXPECT_NEAR(h.latency_p99_ms(), 99.0, 1.0);
  EXPECT_EQ(std::string(h.last_error().c_str()), "mapunc/ego_state: velocity_mps.x: is NaN");

  // Nothing arrived since the last report: a periodic input starves -> DEGRADED.
  const msg::ServiceHealth starving = reporter.BuildReport();
  EXPECT_EQ(starving.state(), msg::HEALTH_DEGRADED);
  EXPECT_EQ(starving.inputs()[0].rate_hz(), 0.0f);
  EXPECT_NE(std::string(starving.last_error().c_str()).find("no samples on mapunc/ego_state"),
            std::string::npos);

  reporter.SetState(HealthState::kError, "model file unreadable");
  received = 30;
  const msg::ServiceHealth error = reporter.BuildReport();
  EXPECT_EQ(error.state(), msg::HEALTH_ERROR);
  EXPECT_EQ(std::string(error.last_error().c_str()), "model file unreadable");
}

// Health says what the service produces: an output below half its nominal
// rate is DEGRADED though every input flows; an error that has passed is
// cleared once the service is OK again.
TEST(HealthReporterTest, ASlowOutputIsDegradedAndPassedErrorsAreCleared) {
  Participant participant(Domain(17), "health_output_test");
  HealthReporterOptions opts;
  opts.period = std::chrono::hours(1);
  opts.log_every = std::chrono::milliseconds(0);
  opts.error_hold = std::chrono::milliseconds(0);
  HealthReporter reporter(participant, "mapper", opts);
  std::atomic<uint64_t> published{0};
  reporter.SetOutput(
      [&] {
        EndpointStats s;
        s.published = published;
        return s;
      },
      10.0);
  // The rate window needs half a second of time to pass; the outcome is set by the counts.
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  published = 1;  // ~1.7 Hz against 10 Hz nominal
  const msg::ServiceHealth slow = reporter.BuildReport();
  EXPECT_EQ(slow.state(), msg::HEALTH_DEGRADED);
  EXPECT_NE(std::string(slow.last_error().c_str()).find("output at"), std::string::npos)
      << slow.last_error().c_str();

  reporter.CountRejected("mapunc/ego_state", "velocity_mps.x: is NaN");
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  published = 11;  // ~17 Hz
  const msg::ServiceHealth ok = reporter.BuildReport();
  EXPECT_EQ(ok.state(), msg::HEALTH_OK);
  EXPECT_EQ(std::string(ok.last_error().c_str()), "") << "the passed error is cleared";
}

TEST(HealthReporterTest, ReportsArriveOnTheHealthTopic) {
  Participant participant(Domain(17), "health_topic_test");
  Inbox inbox;
  auto reader = participant.CreateReader<msg::ServiceHealth>(kHealthTopic, &inbox);
  HealthReporterOptions opts;
  opts.period = std::chrono::milliseconds(100);
  opts.log_every = std::chrono::milliseconds(200);
  HealthReporter reporter(participant, "predictor", opts);
  reporter.SetState(HealthState::kDegraded, "no map yet");

  std::optional<msg::ServiceHealth> got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  // Wait for the third report: by then the reporter has also logged its status line.
  while ((!got || got->header().seq() < 3) && std::chrono::steady_clock::now() < end) {
    inbox.WaitFor(std::chrono::milliseconds(100));
    while (auto h = reader->Take()) got = std::move(h);
  }
  ASSERT_TRUE(got.has_value()) << "no health report within 30 s";
  EXPECT_EQ(std::string(got->service().c_str()), "predictor");
  EXPECT_EQ(got->state(), msg::HEALTH_DEGRADED);
  EXPECT_EQ(std::string(got->last_error().c_str()), "no map yet");
  EXPECT_GE(got->header().seq(), 3u);
}

TEST(HealthReporterTest, MoreReasonsThanTheBoundAreCountedAsOther) {
  Participant participant(Domain(17), "health_test");
  HealthReporterOptions opts;
  opts.period = std::chrono::hours(1);
  opts.log_every = std::chrono::milliseconds(0);
  HealthReporter reporter(participant, "mapper", opts);
  reporter.AddInput("mapunc/tracks", 0.0, [] { return EndpointStats{}; });
  const char* texts[] = {"is NaN",
                         "implausibly large",
                         "exceed the bound",
                         "unknown object class",
                         "frame_id",
                         "appears twice",
                         "on the topic of",
                         "unsupported encoding",
                         "not a JPEG",
                         "JPEG header says",
                         "corrupt JPEG",
                         "x_px",
                         "camera rig changed",
                         "header.stamp_ns: -1",
                         "late or repeated",
                         "needs at least",
                         "is outside [",
                         "who knows"};
  for (const char* t : texts) reporter.CountRejected("mapunc/tracks", t);
  const msg::ServiceHealth h = reporter.BuildReport();
  ASSERT_EQ(h.inputs().size(), 1u);
  EXPECT_EQ(h.inputs()[0].rejected(), 18u);
  EXPECT_EQ(h.inputs()[0].rejected_by_reason().size(), kMaxRejectionReasons);
  uint64_t sum = 0;
  for (const auto& r : h.inputs()[0].rejected_by_reason()) sum += r.count();
  EXPECT_EQ(sum, 18u);
}

TEST(HealthReporterTest, OverlongServiceNameIsAStartupError) {
  Participant participant(Domain(17), "health_name_test");
  EXPECT_THROW(HealthReporter(participant, std::string(33, 's')), DdsError);
}

}  // namespace
}  // namespace mapunc::dds
