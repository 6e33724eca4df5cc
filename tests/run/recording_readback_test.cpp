// Reading a run's recording back: arrivals per topic with their writer and
// sequence number, the inputs each map and prediction names, the services'
// health reports, the camera monitor's arrivals; bad samples counted.
#include "run/recording_readback.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "dds/bag_io.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::run {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kT0 = 1'700'000'000'000'000'000LL;

void SetHeader(msg::MessageHeader& h, int64_t stamp, uint32_t seq, const char* producer,
               std::vector<int64_t> inputs = {}, int64_t publish = 0) {
  h.stamp_ns(stamp);
  h.seq(seq);
  h.producer(producer);
  h.input_stamps_ns(inputs);
  h.publish_time_ns(publish);
}

msg::ProbVectorMap Map(int64_t stamp, uint32_t seq, std::vector<int64_t> cameras, int64_t publish) {
  msg::ProbVectorMap m;
  SetHeader(m.header(), stamp, seq, "mapunc-mapper", cameras, publish);
  return m;
}

msg::PredictedTrajectories Prediction(int64_t stamp, uint32_t seq, bool map_used,
                                      std::vector<int64_t> inputs) {
  msg::PredictedTrajectories p;
  SetHeader(p.header(), stamp, seq, "mapunc-predictor", inputs);
  p.map_used(map_used);
  return p;
}

msg::ServiceHealth Health(const char* service, uint32_t seq, msg::HealthState state, float p50,
                          float p99, uint64_t outputs, const char* last_error = "") {
  msg::ServiceHealth h;
  SetHeader(h.header(), kT0 + seq, seq, service);
  h.service(service);
  h.state(state);
  h.latency_p50_ms(p50);
  h.latency_p99_ms(p99);
  h.outputs_published(outputs);
  h.last_error(last_error);
  return h;
}

class RecordingReadBack : public ::testing::Test {
 protected:
  RecordingReadBack() {
    bag_ = std::make_unique<BagWriter>(path_);
    for (const char* t : {dds::kMapTopic, dds::kPredictionsTopic, dds::kHealthTopic,
                          dds::kTracksTopic, dds::kEgoStateTopic})
      dds::AddRegisteredTopic(*bag_, t);
  }
  ~RecordingReadBack() override { fs::remove(path_); }
  template <class T>
  void Write(const char* topic, const T& sample, int64_t receive_ns) {
    ASSERT_TRUE(dds::WriteSample(*bag_, topic, sample, receive_ns));
  }
  RecordedTraffic ReadBack(const std::vector<CameraArrival>& cameras = {}) {
    bag_.reset();
    return ReadRecordedTraffic(BagReader(path_), cameras);
  }
  const std::string path_ =
      (fs::temp_directory_path() / ("mapunc-readback-" + std::to_string(::getpid()) + ".db3"))
          .string();
  std::unique_ptr<BagWriter> bag_;
};

TEST_F(RecordingReadBack, CountsEachArrivalWithItsReceiveTimeWriterAndSequence) {
  Write(dds::kMapTopic, Map(kT0, 1, {kT0 - 5}, kT0 + 10), kT0 + 20);
  Write(dds::kMapTopic, Map(kT0 + 100, 2, {kT0 + 95}, kT0 + 110), kT0 + 120);
  msg::TrackedObjects t;
  SetHeader(t.header(), kT0, 7, "mapunc-bridge");
  Write(dds::kTracksTopic, t, kT0 + 3);
  const RecordedTraffic r = ReadBack();
  ASSERT_EQ(r.arrivals.at(dds::kMapTopic).size(), 2u);
  EXPECT_EQ(r.arrivals.at(dds::kMapTopic)[1].receive_ns, kT0 + 120);
  EXPECT_EQ(r.arrivals.at(dds::kMapTopic)[1].seq, 2u);
  EXPECT_EQ(r.arrivals.at(dds::kMapTopic)[1].producer, "mapunc-mapper");
  ASSERT_EQ(r.arrivals.at(dds::kTracksTopic).size(), 1u);
  EXPECT_EQ(r.arrivals.at(dds::kTracksTopic)[0].producer, "mapunc-bridge");
  EXPECT_EQ(r.arrivals.at(dds::kTracksTopic)[0].seq, 7u);
}

TEST_F(RecordingReadBack, TracesEachMapToItsCameraStampsAndPublishTime) {
  Write(dds::kMapTopic, Map(kT0, 1, {kT0 - 30, kT0 - 10}, kT0 + 44), kT0 + 50);
  const RecordedTraffic r = ReadBack();
  ASSERT_EQ(r.latency.map_inputs.count(kT0), 1u);
  EXPECT_EQ(r.latency.map_inputs.at(kT0), (std::vector<int64_t>{kT0 - 30, kT0 - 10}));
  EXPECT_EQ(r.latency.map_publish_ns.at(kT0), kT0 + 44);
}

TEST_F(RecordingReadBack, TakesAPredictionsMapAndTracksFromItsInputStampsOnlyWhenAMapWasUsed) {
  // [map stamp, tracks stamp]; a fallback prediction (map_used false) names no map.
  Write(dds::kPredictionsTopic, Prediction(kT0 + 200, 1, true, {kT0 + 100, kT0 + 190}), kT0 + 300);
  Write(dds::kPredictionsTopic, Prediction(kT0 + 400, 2, false, {kT0 + 100, kT0 + 390}), kT0 + 500);
  // No inputs at all: the tracks are the prediction's own stamp.
  Write(dds::kPredictionsTopic, Prediction(kT0 + 600, 3, true, {}), kT0 + 700);
  const RecordedTraffic r = ReadBack();
  ASSERT_EQ(r.predictions.size(), 3u);
  EXPECT_EQ(r.predictions[0].stamp_ns, kT0 + 200);
  EXPECT_EQ(r.predictions[0].map_stamp_ns, kT0 + 100);
  EXPECT_EQ(r.predictions[0].tracks_stamp_ns, kT0 + 190);
  EXPECT_EQ(r.predictions[1].map_stamp_ns, 0);
  EXPECT_EQ(r.predictions[1].tracks_stamp_ns, kT0 + 390);
  EXPECT_EQ(r.predictions[2].map_stamp_ns, 0);
  EXPECT_EQ(r.predictions[2].tracks_stamp_ns, kT0 + 600);
  ASSERT_EQ(r.latency.predictions.size(), 3u);
  EXPECT_EQ(r.latency.predictions[0].receive_ns, kT0 + 300);
  EXPECT_EQ(r.latency.predictions[0].map_stamp_ns, kT0 + 100);
  EXPECT_EQ(r.latency.predictions[1].map_stamp_ns, 0);
}

TEST_F(RecordingReadBack, TakesHealthLatencyOnlyFromReportsThatCarryAFigure) {
  Write(dds::kHealthTopic, Health("mapunc-mapper", 1, msg::HEALTH_OK, 0.0f, 0.0f, 0), kT0 + 1);
  Write(dds::kHealthTopic, Health("mapunc-mapper", 2, msg::HEALTH_OK, NAN, NAN, 5), kT0 + 2);
  Write(dds::kHealthTopic,
        Health("mapunc-mapper", 3, msg::HEALTH_DEGRADED, 30.0f, 45.0f, 120, "camera late"),
        kT0 + 3);
  Write(dds::kHealthTopic, Health("mapunc-mapper", 4, msg::HEALTH_OK, 28.0f, 40.0f, 130), kT0 + 4);
  const RecordedTraffic r = ReadBack();
  ASSERT_EQ(r.health_latency.at("mapunc-mapper").size(), 2u);
  EXPECT_EQ(r.health_latency.at("mapunc-mapper")[0].cycles, 120u);
  EXPECT_DOUBLE_EQ(r.health_latency.at("mapunc-mapper")[0].p50_ms, 30.0);
  EXPECT_DOUBLE_EQ(r.health_latency.at("mapunc-mapper")[0].p99_ms, 45.0);
  // Every report counts towards the states, and the last error stays.
  const auto& states = r.health_states.at("mapunc-mapper");
  int64_t total = 0;
  for (const auto& [state, n] : states) total += n;
  EXPECT_EQ(total, 4);
  EXPECT_EQ(states.size(), 2u);
  EXPECT_EQ(r.health_last_error.at("mapunc-mapper"), "camera late");
  EXPECT_EQ(r.arrivals.at(dds::kHealthTopic).size(), 4u);
}

TEST_F(RecordingReadBack, AddsTheCameraArrivalsAndKeepsTheEarliestPublishTimeOfAStamp) {
  std::vector<CameraArrival> cameras = {
      {0, kT0, kT0 + 9, kT0 + 12, 1, "mapunc-bridge"},
      {3, kT0, kT0 + 4, kT0 + 8, 1, "mapunc-bridge"},  // same stamp, published earlier
      {0, kT0 + 83, kT0 + 90, kT0 + 95, 2, "mapunc-bridge"},
  };
  const RecordedTraffic r = ReadBack(cameras);
  EXPECT_EQ(r.latency.camera_publish_ns.at(kT0), kT0 + 4);
  EXPECT_EQ(r.latency.camera_publish_ns.at(kT0 + 83), kT0 + 90);
  const auto& front = r.arrivals.at(dds::CameraImageTopic("CAM_FRONT"));
  ASSERT_EQ(front.size(), 2u);
  EXPECT_EQ(front[1].receive_ns, kT0 + 95);
  EXPECT_EQ(front[1].seq, 2u);
  EXPECT_EQ(r.arrivals.at(dds::CameraImageTopic("CAM_BACK")).size(), 1u);
}

TEST_F(RecordingReadBack, CountsASampleThatDoesNotDecodeAndSkipsIt) {
  Write(dds::kMapTopic, Map(kT0, 1, {kT0 - 5}, kT0 + 10), kT0 + 20);
  BagMessage garbage;
  garbage.topic = dds::kMapTopic;
  garbage.receive_time_ns = kT0 + 30;
  garbage.data = {0x00, 0x01, 0x02};
  ASSERT_TRUE(bag_->Write(garbage));
  const RecordedTraffic r = ReadBack();
  EXPECT_EQ(r.undecodable.at(dds::kMapTopic), 1);
  EXPECT_EQ(r.arrivals.at(dds::kMapTopic).size(), 1u);
}

}  // namespace
}  // namespace mapunc::run
