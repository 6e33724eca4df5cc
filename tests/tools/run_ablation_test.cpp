// The ablation replay of `mapunc run`: fed the map each live prediction named,
// also when that map was recorded after the tracks (the live predictor holds
// a tracks message until the next map arrives).
#include "tools/run_ablation.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "tests/predictor_service/service_fixtures.hpp"

namespace mapunc::tools::run_ablation {
namespace {

namespace fs = std::filesystem;
using namespace predictor_service::testing;

TEST(RunAblation, UsesTheNamedMapEvenWhenItWasRecordedAfterTheTracks) {
  const fs::path path =
      fs::temp_directory_path() / ("mapunc-ablation-" + std::to_string(::getpid()) + ".db3");
  std::unordered_map<int64_t, int64_t> live_map_of_tracks;
  {
    BagWriter bag(path.string());
    for (const char* t : {dds::kMapTopic, dds::kTracksTopic, dds::kEgoStateTopic})
      dds::AddRegisteredTopic(bag, t);
    for (int k = 0; k < 5; ++k) {
      msg::EgoState e;
      ASSERT_TRUE(dds::ToMsg(Ego(k), &e).ok());
      ASSERT_TRUE(dds::WriteSample(bag, dds::kEgoStateTopic, e, kT0 + k * kStep));
      msg::TrackedObjects t;
      ASSERT_TRUE(dds::ToMsg(Tracks(k), &t).ok());
      ASSERT_TRUE(dds::WriteSample(bag, dds::kTracksTopic, t, kT0 + k * kStep + 1));
      // The map this tracks message was predicted with, stamped (and recorded) 40 ms later.
      VectorMap m = Map(k);
      m.stamp_ns += 40'000'000;
      ASSERT_TRUE(dds::WriteMap(bag, m, kT0 + k * kStep + 60'000'000).ok());
      live_map_of_tracks[kT0 + k * kStep] = m.stamp_ns;
    }
  }
  const BagReader bag(path.string());
  const ReplayResult r = Replay(bag, Config(0), live_map_of_tracks);
  EXPECT_EQ(r.maps_missing, 0);
  EXPECT_EQ(r.rejected, 0);
  ASSERT_EQ(r.sets.size(), 5u);
  for (bool used : r.map_used) EXPECT_TRUE(used);
  fs::remove(path);
}

}  // namespace
}  // namespace mapunc::tools::run_ablation
