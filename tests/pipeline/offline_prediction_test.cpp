#include "pipeline/offline_prediction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mapunc::pipeline {
namespace {

// A straight road along +x with boundaries at y = +-5 m and one divider.
VectorMap StraightRoad(int64_t stamp, double ego_x, double b) {
  VectorMap m;
  m.stamp_ns = stamp;
  m.ego_pose = {ego_x, 0.0, 0.0};
  for (double y : {-5.0, 0.0, 5.0}) {
    MapElement e;
    e.id = static_cast<uint32_t>(y + 10);
    e.class_probs = {0, 0, 0, 0};
    e.class_probs[y == 0.0 ? 0 : 2] = 1.0;
    e.score = 0.9;
    for (int i = 0; i < 20; ++i) e.vertices.push_back({-30.0 + 3.0 * i, y, b, b});
    m.elements.push_back(e);
  }
  return m;
}

OfflinePredictionInputs Drive(int steps) {
  OfflinePredictionInputs in;
  in.predict_ego = false;
  for (int k = 0; k < steps; ++k) {
    const int64_t t = 1'000'000'000LL + k * 100'000'000LL;
    TrackedObjects tr;
    tr.stamp_ns = t;
    AgentState a;
    a.id = 7;
    a.cls = AgentClass::kVehicle;
    a.x_m = 1.0 * k;  // 10 m/s along x
    a.y_m = -2.5;
    a.vx_mps = 10.0;
    a.length_m = 4.5;
    a.width_m = 1.9;
    tr.agents.push_back(a);
    in.tracks.push_back(tr);
    in.maps.push_back(StraightRoad(t - 50'000'000, a.x_m, 0.3));
    in.requests.push_back({t, t - 50'000'000, t});
  }
  return in;
}

TEST(OfflinePredictionTest, OneSetPerRequestWithTheNamedInputs) {
  const OfflinePredictionInputs in = Drive(25);
  prediction::PredictorOptions opt;
  OfflinePredictionCounts counts;
  const auto sets = RerunPredictor(in, opt, &counts);
  ASSERT_EQ(sets.size(), in.requests.size());
  EXPECT_EQ(counts.made, 25);
  EXPECT_EQ(counts.map_missing, 0);
  for (size_t i = 0; i < sets.size(); ++i) {
    EXPECT_EQ(sets[i].tracks_stamp_ns, in.requests[i].tracks_stamp_ns);
    EXPECT_EQ(sets[i].map_stamp_ns, in.requests[i].map_stamp_ns);
  }
  // With a full history the agent is predicted forward along the road.
  const PredictionSet& last = sets.back();
  ASSERT_EQ(last.agents.size(), 1u);
  EXPECT_EQ(last.agents[0].agent_id, 7u);
  ASSERT_FALSE(last.agents[0].modes.empty());
  double psum = 0.0;
  for (const auto& m : last.agents[0].modes) {
    psum += m.probability;
    ASSERT_FALSE(m.steps.empty());
    EXPECT_GT(m.steps.back().x, 24.0 + 10.0);  // moved forward from x = 24
  }
  EXPECT_NEAR(psum, 1.0, 1e-6);
}

TEST(OfflinePredictionTest, MissingMapFallsBackAndIsCounted) {
  OfflinePredictionInputs in = Drive(5);
  in.maps.clear();
  OfflinePredictionCounts counts;
  const auto sets = RerunPredictor(in, prediction::PredictorOptions(), &counts);
  EXPECT_EQ(counts.map_missing, 5);
  for (const auto& s : sets) EXPECT_EQ(s.map_stamp_ns, 0);
}

TEST(OfflinePredictionTest, SameInputsSameOutputs) {
  const OfflinePredictionInputs in = Drive(22);
  prediction::PredictorOptions opt;
  const auto a = RerunPredictor(in, opt);
  const auto b = RerunPredictor(in, opt);
  ASSERT_EQ(a.size(), b.size());
  const auto& ma = a.back().agents.at(0).modes;
  const auto& mb = b.back().agents.at(0).modes;
  ASSERT_EQ(ma.size(), mb.size());
  for (size_t i = 0; i < ma.size(); ++i) {
    EXPECT_DOUBLE_EQ(ma[i].probability, mb[i].probability);
    EXPECT_DOUBLE_EQ(ma[i].steps.back().x, mb[i].steps.back().x);
  }
}

}  // namespace
}  // namespace mapunc::pipeline
