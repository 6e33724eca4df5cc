// The ablation replay of `mapunc run`: fed the map each live prediction named,
// also when that map was recorded after the tracks (the live predictor holds
// a tracks message until the next map arrives).
#include "run/ablation_replay.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "dds/bag_io.hpp"
#include "dds/topic_registry.hpp"
#include "tests/prediction/engine_fixtures.hpp"
#include "tests/support/shipped_config.hpp"

namespace mapunc::run {
namespace {

namespace fs = std::filesystem;
using namespace prediction::testing;

// Five cycles: ego, tracks, then the map those tracks were predicted with,
// stamped 40 ms after the tracks and recorded 60 ms after them. Returns the
// tracks stamp -> map stamp a live predictor would have named.
std::unordered_map<int64_t, int64_t> WriteCyclesWithLateMaps(const std::string& path) {
  std::unordered_map<int64_t, int64_t> live_map_of_tracks;
  BagWriter bag(path);
  for (const char* t : {dds::kMapTopic, dds::kTracksTopic, dds::kEgoStateTopic})
    dds::AddRegisteredTopic(bag, t);
  for (int k = 0; k < 5; ++k) {
    msg::EgoState e;
    EXPECT_TRUE(dds::ToMsg(Ego(k), &e).ok());
    EXPECT_TRUE(dds::WriteSample(bag, dds::kEgoStateTopic, e, kT0 + k * kStep));
    msg::TrackedObjects t;
    EXPECT_TRUE(dds::ToMsg(Tracks(k), &t).ok());
    EXPECT_TRUE(dds::WriteSample(bag, dds::kTracksTopic, t, kT0 + k * kStep + 1));
    VectorMap m = Map(k);
    m.stamp_ns += 40'000'000;
    EXPECT_TRUE(dds::WriteMap(bag, m, kT0 + k * kStep + 60'000'000).ok());
    live_map_of_tracks[kT0 + k * kStep] = m.stamp_ns;
  }
  return live_map_of_tracks;
}

class AblationReplay : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove(path_); }
  const std::string path_ =
      (fs::temp_directory_path() / ("mapunc-ablation-" + std::to_string(::getpid()) + ".db3"))
          .string();
};

TEST_F(AblationReplay, UsesTheNamedMapEvenWhenItWasRecordedAfterTheTracks) {
  const auto live_map_of_tracks = WriteCyclesWithLateMaps(path_);
  const BagReader bag(path_);
  const ReplayResult r =
      ReplayPredictor(bag, mapunc::testing::ShippedPredictorOptions(),
                      mapunc::testing::ShippedEngineOptions(), live_map_of_tracks);
  EXPECT_EQ(r.maps_missing, 0);
  EXPECT_EQ(r.rejected, 0);
  ASSERT_EQ(r.sets.size(), 5u);
  for (bool used : r.map_used) EXPECT_TRUE(used);
}

TEST_F(AblationReplay, CountsANamedMapThatWasNotRecordedAndPredictsWithoutIt) {
  auto live_map_of_tracks = WriteCyclesWithLateMaps(path_);
  // The first cycle names a map the recording does not hold.
  live_map_of_tracks[kT0] = kT0 + 7;
  const BagReader bag(path_);
  const ReplayResult r =
      ReplayPredictor(bag, mapunc::testing::ShippedPredictorOptions(),
                      mapunc::testing::ShippedEngineOptions(), live_map_of_tracks);
  EXPECT_EQ(r.maps_missing, 1);
  ASSERT_EQ(r.sets.size(), 5u);
  EXPECT_FALSE(r.map_used[0]);
  for (size_t i = 1; i < r.map_used.size(); ++i) EXPECT_TRUE(r.map_used[i]) << i;
}

TEST_F(AblationReplay, MakesASetOnlyWhereTheLivePredictorMadeOne) {
  auto live_map_of_tracks = WriteCyclesWithLateMaps(path_);
  live_map_of_tracks.erase(kT0 + 2 * kStep);
  const BagReader bag(path_);
  const ReplayResult r =
      ReplayPredictor(bag, mapunc::testing::ShippedPredictorOptions(),
                      mapunc::testing::ShippedEngineOptions(), live_map_of_tracks);
  ASSERT_EQ(r.sets.size(), 4u);
  for (const auto& s : r.sets) EXPECT_NE(s.stamp_ns, kT0 + 2 * kStep);
}

}  // namespace
}  // namespace mapunc::run
