// Every malformed-input case for the predictor's inputs (maps, tracks, ego
// states; dds/bad_samples.hpp), one test each: good 10 Hz ticks, with the bad
// sample sent after every third one. The bad samples are counted in health
// under their reason key, and every good tick is still predicted.
#include <gtest/gtest.h>

#include "dds/bad_samples.hpp"
#include "tests/predictor_service/predictor_world.hpp"
#include "tests/support/rejection_count.hpp"

namespace mapunc::predictor_service {
namespace {

using namespace std::chrono_literals;
using namespace testing;

constexpr int kDomain = 132;

std::string TopicOf(dds::BadTarget t) {
  switch (t) {
    case dds::BadTarget::kTrackedObjects:
      return dds::kTracksTopic;
    case dds::BadTarget::kEgoState:
      return dds::kEgoStateTopic;
    default:
      return dds::kMapTopic;
  }
}

class PredictorBadInput : public ::testing::TestWithParam<dds::BadCase> {};

TEST_P(PredictorBadInput, IsCountedByReasonAndEveryGoodTickIsStillPredicted) {
  const dds::BadCase& bad = GetParam();
  const std::string topic = TopicOf(bad.target);
  const PredictorServiceConfig c = Config(kDomain);
  World w(c.dds);
  RunningNode run(c);
  ASSERT_TRUE(w.Handshake()) << "the node never predicted a handshake tick";
  constexpr int kTicks = 24;
  int sent_bad = 0;
  for (int k = 0; k < kTicks; ++k) {
    w.Write(k, true, false);
    if (k >= 3 && k % 3 == 0) {
      const int64_t last = kT0 + k * kStep;
      if (bad.target == dds::BadTarget::kTrackedObjects) {
        msg::TrackedObjects t;
        ASSERT_TRUE(dds::ToMsg(Tracks(k), &t).ok());
        dds::Spoil(bad, last, &t);
        ASSERT_TRUE(w.tracks->Write(t)) << "the bad sample could not be sent";
      } else if (bad.target == dds::BadTarget::kEgoState) {
        msg::EgoState e;
        ASSERT_TRUE(dds::ToMsg(Ego(k), &e).ok());
        dds::Spoil(bad, last, &e);
        ASSERT_TRUE(w.ego->Write(e)) << "the bad sample could not be sent";
      } else {
        msg::ProbVectorMap m;
        ASSERT_TRUE(dds::ToMsg(Map(k), true, &m).ok());
        dds::Spoil(bad, last, &m);
        ASSERT_TRUE(w.map->Write(m)) << "the bad sample could not be sent";
      }
      ++sent_bad;
    }
    EXPECT_TRUE(w.DrainUntil([&] { return w.PredictedTracksOf(k); }))
        << "no prediction of good tick " << k << " (" << bad.name << ")";
  }
  // Each predicted once: the bad tracks (same or implausible stamps) never were.
  EXPECT_EQ(w.got.size(), static_cast<size_t>(kTicks));
  EXPECT_GT(sent_bad, 0);
  // Beyond an IDL bound: refused on the CDR bytes before decoding
  // (dds/cdr_bounds.hpp), so Fast DDS drops it and the service never counts it.
  if (std::string(bad.reason) == "over_bound") return;
  // Counted under its reason in a health report (1 Hz: wait for the next ones).
  EXPECT_TRUE(w.DrainUntil(
      [&] {
        return !w.got_health.empty() &&
               mapunc::testing::RejectedAs(w.got_health.back(), topic, bad.reason) > 0;
      },
      5s))
      << bad.name << " on " << topic << " not counted as " << bad.reason << "; last error: "
      << (w.got_health.empty() ? "(no health)" : w.got_health.back().last_error().c_str());
}

std::vector<dds::BadCase> PredictorCases() {
  std::vector<dds::BadCase> out;
  for (const char* topic : {dds::kTracksTopic, dds::kEgoStateTopic, dds::kMapTopic})
    for (const auto& c : dds::BadCasesForTopic(topic)) out.push_back(c);
  return out;
}

std::string CaseName(const ::testing::TestParamInfo<dds::BadCase>& info) {
  const char* prefix = info.param.target == dds::BadTarget::kTrackedObjects ? "tracks_"
                       : info.param.target == dds::BadTarget::kEgoState     ? "ego_"
                                                                            : "map_";
  return prefix + std::string(info.param.name);
}

INSTANTIATE_TEST_SUITE_P(AllCases, PredictorBadInput, ::testing::ValuesIn(PredictorCases()),
                         CaseName);

}  // namespace
}  // namespace mapunc::predictor_service
