// Every malformed-input case for the mapper's inputs (camera images, the
// camera rig, ego states; dds/bad_samples.hpp), one test each: good 10 Hz
// ticks of all six cameras, with the bad sample sent after every third one
// (for images: on CAM_FRONT_LEFT, after its good frame). The bad samples are
// counted in health under their reason key, and maps keep coming.
#include <gtest/gtest.h>

#include "dds/bad_samples.hpp"
#include "tests/mapper_service/mapper_world.hpp"
#include "tests/support/rejection_count.hpp"

namespace mapunc::mapper_service {
namespace {

using namespace std::chrono_literals;
using namespace testing;

constexpr int kDomain = 131;
constexpr int kBadCamera = 2;  // CAM_FRONT_LEFT

std::string TopicOf(dds::BadTarget t) {
  switch (t) {
    case dds::BadTarget::kCameraImage:
      return dds::CameraImageTopic(kCameraChannels[kBadCamera]);
    case dds::BadTarget::kCameraRig:
      return dds::kCameraRigTopic;
    default:
      return dds::kEgoStateTopic;
  }
}

class MapperBadInput : public ::testing::TestWithParam<dds::BadCase> {};

TEST_P(MapperBadInput, IsCountedByReasonAndMapsKeepComing) {
  const dds::BadCase& bad = GetParam();
  const std::string topic = TopicOf(bad.target);
  const MapperServiceConfig c = Config(kDomain);
  World w(c.dds);
  RunningNode run(c);
  ASSERT_TRUE(w.cams[0]->WaitForMatch(1, 5s));
  ASSERT_TRUE(w.maps->WaitForMatch(1, 5s));
  std::vector<msg::ProbVectorMap> maps;
  std::vector<msg::ServiceHealth> health;
  const auto collect = [&] {
    while (auto m = w.maps->Take()) maps.push_back(*m);
    while (auto h = w.health->Take())
      if (std::string(h->service().c_str()) == "mapunc-mapper") health.push_back(*h);
  };
  constexpr int kTicks = 30;
  constexpr int kFirstBad = 6;
  int64_t t = 1'700'000'000'000'000'000LL;
  const int64_t first_bad_t = t + kFirstBad * 100'000'000LL;
  int sent_bad = 0;
  for (int k = 0; k < kTicks; ++k, t += 100'000'000LL) {
    w.Publish(t, {0, 1, 2, 3, 4, 5});
    if (k >= kFirstBad && k % 3 == 0) {
      bool written = false;
      if (bad.target == dds::BadTarget::kCameraImage) {
        const int64_t stamp = t + 5'000'000LL * kBadCamera;  // the good frame's, as Publish sends
        msg::CameraImage m;
        m.header().stamp_ns(stamp);
        m.header().frame_id(std::string("camera:") + kCameraChannels[kBadCamera]);
        m.camera_id(kCameraChannels[kBadCamera]);
        m.encoding("jpeg");
        m.width_px(1600);
        m.height_px(900);
        m.data(Images().data[kBadCamera]);
        dds::Spoil(bad, stamp, &m);
        written = w.cams[kBadCamera]->Write(m);
      } else if (bad.target == dds::BadTarget::kCameraRig) {
        msg::CameraRig r;
        EXPECT_TRUE(dds::ToMsg(mapping::NuScenesRig(), t, &r).ok());
        dds::Spoil(bad, t, &r);
        written = w.rig->Write(r);
      } else {
        EgoState e;
        e.stamp_ns = t;
        msg::EgoState em;
        EXPECT_TRUE(dds::ToMsg(e, &em).ok());
        dds::Spoil(bad, t, &em);
        written = w.ego->Write(em);
      }
      EXPECT_TRUE(written) << "the bad sample could not be sent";
      ++sent_bad;
    }
    const auto tick_end = std::chrono::steady_clock::now() + 100ms;
    while (std::chrono::steady_clock::now() < tick_end) {
      w.inbox.WaitFor(10ms);
      collect();
    }
  }
  EXPECT_EQ(sent_bad, 8);
  // Counted under its reason in a health report (1 Hz: wait for the next ones).
  const auto counted = [&] {
    return !health.empty() && mapunc::testing::RejectedAs(health.back(), topic, bad.reason) > 0;
  };
  for (auto end = std::chrono::steady_clock::now() + 5s;
       !counted() && std::chrono::steady_clock::now() < end;) {
    w.inbox.WaitFor(50ms);
    collect();
  }
  // Beyond an IDL bound: refused on the CDR bytes before decoding
  // (dds/cdr_bounds.hpp), so Fast DDS drops it and the service never counts it.
  if (std::string(bad.reason) != "over_bound") {
    EXPECT_TRUE(counted()) << bad.name << " on " << topic << " not counted as " << bad.reason
                           << "; last error: "
                           << (health.empty() ? "(no health)" : health.back().last_error().c_str());
  }
  // Maps of the sets sent since the first bad sample: a third of the 24 ticks
  // at least (the other mapper node tests ask a fifth: a loaded machine maps
  // fewer sets, never because of the bad input).
  size_t after = 0;
  for (const auto& m : maps)
    if (!m.header().input_stamps_ns().empty() && m.header().input_stamps_ns()[0] >= first_bad_t)
      ++after;
  EXPECT_GE(after, static_cast<size_t>((kTicks - kFirstBad) / 3)) << bad.name;
}

std::vector<dds::BadCase> MapperCases() {
  std::vector<dds::BadCase> out;
  for (const std::string& topic :
       {TopicOf(dds::BadTarget::kCameraImage), std::string(dds::kCameraRigTopic),
        std::string(dds::kEgoStateTopic)})
    for (const auto& c : dds::BadCasesForTopic(topic)) out.push_back(c);
  return out;
}

std::string CaseName(const ::testing::TestParamInfo<dds::BadCase>& info) {
  const char* prefix = info.param.target == dds::BadTarget::kCameraImage ? "image_"
                       : info.param.target == dds::BadTarget::kCameraRig ? "rig_"
                                                                         : "ego_";
  return prefix + std::string(info.param.name);
}

INSTANTIATE_TEST_SUITE_P(AllCases, MapperBadInput, ::testing::ValuesIn(MapperCases()), CaseName);

}  // namespace
}  // namespace mapunc::mapper_service
