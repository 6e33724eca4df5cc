// Loopback test of mapunc-predictor's node over DDS (localhost profile):
// maps, ego states and tracks in; predictions and health out.
#include "predictor_service/predictor_node.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <thread>

#include "dds/adapters.hpp"
#include "dds/topic_registry.hpp"
#include "prediction/goal_predictor.hpp"
#include "tests/predictor_service/service_fixtures.hpp"

namespace mapunc::predictor_service {
namespace {

using namespace std::chrono_literals;
using namespace testing;

struct World {
  dds::Participant p;
  std::unique_ptr<dds::Writer<msg::ProbVectorMap>> map;
  std::unique_ptr<dds::Writer<msg::TrackedObjects>> tracks;
  std::unique_ptr<dds::Writer<msg::EgoState>> ego;
  dds::Inbox inbox;
  std::unique_ptr<dds::Reader<msg::PredictedTrajectories>> predictions;
  std::unique_ptr<dds::Reader<msg::ServiceHealth>> health;
  std::vector<msg::PredictedTrajectories> got;
  std::vector<msg::ServiceHealth> got_health;
  explicit World(const dds::DdsOptions& o) : p(o, "test-world") {
    map = p.CreateWriter<msg::ProbVectorMap>(dds::kMapTopic);
    tracks = p.CreateWriter<msg::TrackedObjects>(dds::kTracksTopic);
    ego = p.CreateWriter<msg::EgoState>(dds::kEgoStateTopic);
    predictions = p.CreateReader<msg::PredictedTrajectories>(dds::kPredictionsTopic, &inbox, 256);
    health = p.CreateReader<msg::ServiceHealth>(dds::kHealthTopic, &inbox, 64);
  }
  // Takes what has arrived until `done` holds; false after `timeout` (a
  // generous bound: the outcome is decided by the event, not by the wait).
  template <typename Done>
  bool DrainUntil(Done done, std::chrono::milliseconds timeout = 10s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!done()) {
      if (std::chrono::steady_clock::now() > end) return false;
      inbox.WaitFor(10ms);
      while (auto m = predictions->Take()) got.push_back(*m);
      while (auto h = health->Take())
        if (std::string(h->service().c_str()) == "mapunc-predictor") got_health.push_back(*h);
    }
    return true;
  }
  bool PredictedTracksOf(int k) const {
    for (const auto& m : got)
      if (m.header().input_stamps_ns().size() == 2 &&
          m.header().input_stamps_ns()[1] == kT0 + k * kStep)
        return true;
    return false;
  }
  // One 10 Hz tick: ego state, optionally a map, then the tracks.
  void Write(int k, bool with_map, bool corrupt_tracks) {
    msg::EgoState e;
    EXPECT_TRUE(dds::ToMsg(Ego(k), &e).ok());
    ego->Write(e);
    if (with_map) {
      msg::ProbVectorMap m;
      EXPECT_TRUE(dds::ToMsg(Map(k), true, &m).ok());
      map->Write(m);
    }
    msg::TrackedObjects t;
    EXPECT_TRUE(dds::ToMsg(Tracks(k), &t).ok());
    if (corrupt_tracks) t.objects()[0].position_m().x(std::numeric_limits<double>::quiet_NaN());
    tracks->Write(t);
  }
  // A tick whose tracks must be predicted: waits for that prediction.
  void Tick(int k, bool with_map) {
    Write(k, with_map, false);
    EXPECT_TRUE(DrainUntil([&] { return PredictedTracksOf(k); })) << "no prediction of tick " << k;
  }
};

struct RunningNode {
  PredictorNode node;
  std::thread thread;
  explicit RunningNode(const PredictorServiceConfig& c) : node(c), thread([this] { node.Run(); }) {}
  ~RunningNode() {
    node.Stop();
    thread.join();
  }
};

TEST(PredictorNode, LoopbackPredictionsStampedAndDegradedWithoutMap) {
  const PredictorServiceConfig c = Config(40);
  World w(c.dds);
  RunningNode run(c);
  ASSERT_TRUE(w.tracks->WaitForMatch(1, 5s));
  ASSERT_TRUE(w.map->WaitForMatch(1, 5s));
  ASSERT_TRUE(w.ego->WaitForMatch(1, 5s));
  ASSERT_TRUE(w.predictions->WaitForMatch(1, 5s));

  for (int k = 0; k < 25; ++k) w.Tick(k, true);
  ASSERT_EQ(w.got.size(), 25u);  // one output per tracks message
  const msg::PredictedTrajectories& last = w.got.back();
  PredictionSet set;
  ASSERT_TRUE(dds::FromMsg(last, &set).ok());
  EXPECT_EQ(std::string(last.header().frame_id().c_str()), "global");
  ASSERT_EQ(last.header().input_stamps_ns().size(), 2u);
  EXPECT_EQ(last.header().input_stamps_ns()[1], last.header().stamp_ns());
  EXPECT_GE(last.header().input_stamps_ns()[0], kT0);  // a map stamp, not 0
  EXPECT_TRUE(last.map_used());
  EXPECT_TRUE(last.map_uncertainty_used());
  EXPECT_EQ(last.step_ns(), 100'000'000);
  ASSERT_EQ(set.agents.size(), 3u);  // two tracked vehicles and the ego
  int ego = 0;
  for (const auto& a : set.agents) {
    ego += a.agent_id == prediction::kEgoTrackId;
    ASSERT_EQ(a.modes.size(), 6u);
    for (const auto& m : a.modes) EXPECT_EQ(m.steps.size(), 30u);
  }
  EXPECT_EQ(ego, 1);

  // A corrupt tracks message is counted and skipped; the node carries on.
  w.Write(25, true, true);
  EXPECT_TRUE(w.DrainUntil([&] { return run.node.counters().rejected >= 1; }));
  w.Tick(26, true);
  EXPECT_FALSE(w.PredictedTracksOf(25));

  // The map stops: after max_map_age_s the kinematic fallback, health DEGRADED.
  w.got_health.clear();
  for (int k = 27; k < 50; ++k) w.Tick(k, false);
  const msg::PredictedTrajectories& stale = w.got.back();
  EXPECT_FALSE(stale.map_used());
  EXPECT_FALSE(stale.map_uncertainty_used());
  EXPECT_EQ(stale.header().input_stamps_ns()[0], 0);
  EXPECT_EQ(stale.agents().size(), 3u);
  EXPECT_TRUE(w.DrainUntil([&] {
    for (const auto& h : w.got_health)
      if (h.state() == msg::HEALTH_DEGRADED) return true;
    return false;
  })) << "no DEGRADED health after the map stopped";
  EXPECT_GT(run.node.counters().fallback, 0u);
}

}  // namespace
}  // namespace mapunc::predictor_service
