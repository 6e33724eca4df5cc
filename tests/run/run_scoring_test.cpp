// When a run is scored: not after Ctrl-C, not when the services never ran.
// (The scoring itself runs `mapunc eval` processes: tests/tools/cmd_run_test.cpp.)
#include "run/run_scoring.hpp"

#include <gtest/gtest.h>

namespace mapunc::run {
namespace {

TEST(RunScoring, ScoresACompletedRun) {
  EXPECT_TRUE(WorthScoring(SupervisionOutcome{}, RecordedTraffic{}));
}

TEST(RunScoring, DoesNotScoreAnInterruptedRunEvenWithARecording) {
  SupervisionOutcome live;
  live.interrupted = true;
  RecordedTraffic rec;
  rec.predictions.push_back({1, 1, 1});
  EXPECT_FALSE(WorthScoring(live, rec));
}

TEST(RunScoring, DoesNotScoreAFailedRunThatRecordedNothing) {
  SupervisionOutcome live;
  live.failed = true;
  EXPECT_FALSE(WorthScoring(live, RecordedTraffic{}));
}

TEST(RunScoring, ScoresAFailedRunThatRecordedMapsOrPredictions) {
  SupervisionOutcome live;
  live.failed = true;
  RecordedTraffic maps_only;
  maps_only.latency.map_inputs[5] = {1};
  EXPECT_TRUE(WorthScoring(live, maps_only));
  RecordedTraffic predictions_only;
  predictions_only.predictions.push_back({1, 0, 1});
  EXPECT_TRUE(WorthScoring(live, predictions_only));
}

TEST(RunScoring, SaysWhyARecordingHoldsNoMap) {
  RecordedTraffic none;
  EXPECT_EQ(WhyNoMaps(none), "no map was recorded: the drive has no camera images");
  none.arrivals["mapunc/camera/CAM_FRONT/image"] = {};
  none.arrivals["mapunc/tracks"].push_back({});
  EXPECT_EQ(WhyNoMaps(none), "no map was recorded: the drive has no camera images")
      << "a camera topic that carried nothing is no image";
  RecordedTraffic images = none;
  images.arrivals["mapunc/camera/CAM_FRONT/image"].push_back({});
  EXPECT_EQ(WhyNoMaps(images),
            "no map was recorded: the mapper published none (see logs/mapper.log)");
  images.latency.map_inputs[5] = {1};
  EXPECT_EQ(WhyNoMaps(images), "");
}

}  // namespace
}  // namespace mapunc::run
