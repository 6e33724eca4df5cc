#include "predictor_service/tracks_gate.hpp"

#include <gtest/gtest.h>

namespace mapunc::predictor_service {
namespace {

constexpr int64_t kMs = 1'000'000;
using Ints = std::vector<int>;

TEST(TracksGate, HeldUntilTheNextMapArrives) {
  TracksGate<int> g(200 * kMs, 3);
  EXPECT_FALSE(g.OnTracks(1, 0).has_value());
  EXPECT_EQ(g.Release(false, 60 * kMs), Ints{});  // no map yet, wait not over
  EXPECT_EQ(g.Release(true, 70 * kMs), Ints{1});  // a map came
  EXPECT_EQ(g.Release(true, 80 * kMs), Ints{});   // released once
  EXPECT_FALSE(g.Deadline().has_value());
}

TEST(TracksGate, TwoMessagesInAMapGapAreBothReleasedByTheNextMap) {
  TracksGate<int> g(200 * kMs, 3);
  g.OnTracks(1, 0);
  EXPECT_FALSE(g.OnTracks(2, 100 * kMs).has_value());  // nothing lost, nothing stale
  EXPECT_EQ(*g.Deadline(), 200 * kMs);                 // the oldest's
  EXPECT_EQ(g.Release(true, 160 * kMs), (Ints{1, 2}));
}

TEST(TracksGate, WithoutAMapEachIsReleasedWhenItsWaitIsOver) {
  TracksGate<int> g(200 * kMs, 3);
  g.OnTracks(7, 10 * kMs);
  g.OnTracks(8, 110 * kMs);
  EXPECT_EQ(g.Release(false, 209 * kMs), Ints{});
  EXPECT_EQ(g.Release(false, 210 * kMs), Ints{7});
  EXPECT_EQ(*g.Deadline(), 310 * kMs);
  EXPECT_EQ(g.Flush(), Ints{8});
  EXPECT_EQ(g.Flush(), Ints{});
}

TEST(TracksGate, NeverHoldsMoreThanMaxHeld) {
  TracksGate<int> g(1000 * kMs, 2);
  g.OnTracks(1, 0);
  g.OnTracks(2, 0);
  EXPECT_EQ(g.OnTracks(3, 0).value_or(-1), 1);
  EXPECT_EQ(g.Flush(), (Ints{2, 3}));
}

TEST(TracksGate, ZeroWaitPredictsAtOnce) {
  TracksGate<int> g(0, 3);
  g.OnTracks(3, 5 * kMs);
  EXPECT_EQ(g.Release(false, 5 * kMs), Ints{3});
}

}  // namespace
}  // namespace mapunc::predictor_service
