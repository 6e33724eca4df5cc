// The predictor node's outside world in tests: writers of maps, tracks and
// ego states (the engine fixtures' synthetic road), readers of predictions and
// health, and a node on its own thread.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "dds/adapters.hpp"
#include "dds/topic_registry.hpp"
#include "prediction/ego_agent.hpp"
#include "predictor_service/predictor_node.hpp"
#include "tests/predictor_service/service_fixtures.hpp"

namespace mapunc::predictor_service::testing {

using namespace std::chrono_literals;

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
  // Waits until the node's own readers have matched this world's writers.
  // A writer reports its match when it has discovered the node's reader; the
  // reader may discover the writer later, and a volatile reader drops what
  // arrived before that. So ticks before k = 0 (earlier stamps) are sent until
  // one is predicted with the map and the ego: from then on nothing is lost.
  // Their predictions and health are cleared.
  bool Handshake() {
    if (!tracks->WaitForMatch(1, 5s) || !map->WaitForMatch(1, 5s) || !ego->WaitForMatch(1, 5s) ||
        !predictions->WaitForMatch(1, 5s))
      return false;
    for (int k = -kHandshakeTicks; k < 0; ++k) {
      Write(k, true, false);
      if (DrainUntil([&] { return PredictedWithMapAndEgo(k); }, 500ms)) {
        got.clear();
        got_health.clear();
        return true;
      }
    }
    return false;
  }
  bool PredictedWithMapAndEgo(int k) const {
    for (const auto& m : got) {
      if (m.header().input_stamps_ns().size() != 2 ||
          m.header().input_stamps_ns()[1] != kT0 + k * kStep || !m.map_used())
        continue;
      for (const auto& a : m.agents())
        if (a.track_id() == prediction::kEgoTrackId) return true;
    }
    return false;
  }
  static constexpr int kHandshakeTicks = 40;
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

}  // namespace mapunc::predictor_service::testing
