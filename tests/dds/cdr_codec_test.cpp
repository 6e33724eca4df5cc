// Round trip of every IDL type through plain CDR, at its bounds.
#include "dds/cdr_codec.hpp"

#include "dds/topic_probe.hpp"
#include "dds/topic_registry.hpp"

#include <gtest/gtest.h>

#include "tests/dds/full_samples.hpp"

namespace mapunc::dds {
namespace {

using namespace testing;  // NOLINT: test fillers

template <class T>
void ExpectRoundTrip(const T& sample) {
  const std::vector<uint8_t> bytes = SerializeCdr(sample);
  ASSERT_GE(bytes.size(), 4u);
  // Encapsulation: plain CDR, little endian (as on the wire and in rosbag2).
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);
  // A full sample fits the type's declared maximum (what data-sharing reserves).
  EXPECT_LE(bytes.size(), MaxCdrSize<T>());
  T back;
  ASSERT_TRUE(DeserializeCdr(bytes, back));
  EXPECT_TRUE(back == sample);
  EXPECT_EQ(SerializeCdr(back), bytes);
}

TEST(CdrCodecTest, CommonTypesRoundTripAtBounds) {
  const msg::MessageHeader h = FullHeader(123456789);
  ASSERT_EQ(h.frame_id().size(), 32u);
  ASSERT_EQ(h.input_stamps_ns().size(), 16u);
  ExpectRoundTrip(h);
  ExpectRoundTrip(Vec(3.5));
  ExpectRoundTrip(FullPose(-2.0));
}

TEST(CdrCodecTest, CameraTypesRoundTripAtBounds) {
  ExpectRoundTrip(FullCalibration(3));
  const msg::CameraRig rig = FullRig();
  ASSERT_EQ(rig.cameras().size(), 12u);
  ExpectRoundTrip(rig);
  const msg::CameraImage image = FullImage();
  ASSERT_EQ(image.data().size(), 4320000u);
  ASSERT_EQ(image.encoding().size(), 16u);
  ExpectRoundTrip(image);
}

TEST(CdrCodecTest, StateTypesRoundTripAtBounds) {
  ExpectRoundTrip(FullEgo());
  ExpectRoundTrip(FullObject(5));
  const msg::TrackedObjects tracks = FullTracks();
  ASSERT_EQ(tracks.objects().size(), 1024u);
  ExpectRoundTrip(tracks);
}

TEST(CdrCodecTest, MapTypesRoundTripAtBounds) {
  ExpectRoundTrip(FullElement(7));
  const msg::ProbVectorMap map = FullMap();
  ASSERT_EQ(map.elements().size(), 256u);
  ASSERT_EQ(map.elements()[0].vertices().size(), 100u);
  ASSERT_EQ(map.class_names().size(), 8u);
  ASSERT_EQ(map.class_names()[7].size(), 32u);
  ExpectRoundTrip(map);
}

TEST(CdrCodecTest, PredictionTypesRoundTripAtBounds) {
  ExpectRoundTrip(FullMode(2));
  const msg::PredictedTrajectories p = FullPredictions();
  ASSERT_EQ(p.agents().size(), 1024u);
  ASSERT_EQ(p.agents()[0].modes().size(), 10u);
  ASSERT_EQ(p.agents()[0].modes()[0].points().size(), 80u);
  ExpectRoundTrip(p.agents()[0]);
  ExpectRoundTrip(p);
}

TEST(CdrCodecTest, HealthTypesRoundTripAtBounds) {
  ExpectRoundTrip(FullInputRate(1));
  const msg::ServiceHealth h = FullHealth();
  ASSERT_EQ(h.inputs().size(), 16u);
  ASSERT_EQ(h.last_error().size(), 256u);
  ExpectRoundTrip(h);
}

TEST(CdrCodecTest, KnownBytesOfASmallSample) {
  msg::Vector3 v;
  v.x(1.0);
  v.y(0.0);
  v.z(-2.0);
  const std::vector<uint8_t> bytes = SerializeCdr(v);
  // Header, then three little-endian doubles (8-byte aligned after the header).
  const std::vector<uint8_t> want = {0x00, 0x01, 0x00, 0x00,                     //
                                     0,    0,    0,    0,    0, 0, 0xf0, 0x3f,   // 1.0
                                     0,    0,    0,    0,    0, 0, 0,    0,      // 0.0
                                     0,    0,    0,    0,    0, 0, 0,    0xc0};  // -2.0
  EXPECT_EQ(bytes, want);
}

TEST(CdrCodecTest, TruncatedOrForeignBytesAreRejected) {
  msg::ProbVectorMap map;
  map.header(FullHeader(9));
  map.elements().push_back(FullElement(1));
  map.elements().push_back(FullElement(2));
  const std::vector<uint8_t> bytes = SerializeCdr(map);
  for (size_t n = 0; n < bytes.size(); ++n) {
    msg::ProbVectorMap out;
    EXPECT_FALSE(DeserializeCdr(bytes.data(), n, out)) << "accepted a prefix of " << n << " bytes";
  }
  std::vector<uint8_t> xcdr2 = bytes;
  xcdr2[1] = 0x07;  // an XCDR2 encapsulation id: not a plain CDR @final sample
  msg::ProbVectorMap out;
  EXPECT_FALSE(DeserializeCdr(xcdr2, out));
  // A sequence length far beyond the data must not be accepted (nor crash).
  msg::MessageHeader h = FullHeader(1);
  std::vector<uint8_t> hb = SerializeCdr(h);
  const size_t seq_len_at = hb.size() - 16 * 8 - 4;  // input_stamps_ns length field
  hb[seq_len_at] = 0xff;
  hb[seq_len_at + 1] = 0xff;
  hb[seq_len_at + 2] = 0xff;
  hb[seq_len_at + 3] = 0x7f;
  msg::MessageHeader hout;
  EXPECT_FALSE(DeserializeCdr(hb, hout));
}

// Every synthetic sample of every type passes the bound walk (the walk
// mirrors the IDL field by field); a sequence length beyond its bound or the
// bytes is refused before the generated decoder allocates for it.
template <class T>
void WalkAccepts(const std::string& topic) {
  T sample;
  FillSynthetic(sample, 5, topic);
  const std::vector<uint8_t> bytes = SerializeCdr(sample);
  EXPECT_TRUE(CdrWithinBounds<T>(bytes.data(), bytes.size())) << topic;
  T back;
  EXPECT_TRUE(DeserializeCdr(bytes, back)) << topic;
  EXPECT_FALSE(CdrWithinBounds<T>(bytes.data(), 9)) << topic << ": a header cut short";
}

TEST(CdrBounds, EverySyntheticSampleOfEveryTypePasses) {
  WalkAccepts<msg::CameraRig>(kCameraRigTopic);
  WalkAccepts<msg::CameraImage>(CameraImageTopic("CAM_FRONT"));
  WalkAccepts<msg::EgoState>(kEgoStateTopic);
  WalkAccepts<msg::TrackedObjects>(kTracksTopic);
  WalkAccepts<msg::ProbVectorMap>(kMapTopic);
  WalkAccepts<msg::PredictedTrajectories>(kPredictionsTopic);
  WalkAccepts<msg::ServiceHealth>(kHealthTopic);
}

TEST(CdrBounds, ASequenceClaimingBillionsIsRefusedBeforeDecoding) {
  msg::ProbVectorMap m;
  FillSynthetic(m, 1, kMapTopic);
  m.elements().clear();
  m.class_names().clear();
  std::vector<uint8_t> bytes = SerializeCdr(m);
  // The class_names length is the first uint32 after the header and the pose
  // (and the two floats): find it as the 4 zero bytes written for size 0.
  msg::ProbVectorMap one = m;
  one.class_names().push_back("divider");
  const std::vector<uint8_t> with_one = SerializeCdr(one);
  size_t at = 0;
  while (at + 4 <= bytes.size() && bytes[at] == with_one[at]) ++at;
  ASSERT_LT(at + 4, bytes.size());
  bytes[at] = 0x00, bytes[at + 1] = 0x00, bytes[at + 2] = 0x00, bytes[at + 3] = 0xB0;  // ~2.9e9
  EXPECT_FALSE(CdrWithinBounds<msg::ProbVectorMap>(bytes.data(), bytes.size()));
  msg::ProbVectorMap out;
  EXPECT_FALSE(DeserializeCdr(bytes, out));
  msg::TrackedObjects t;
  FillSynthetic(t, 1, kTracksTopic);
  t.objects().resize(1025, t.objects()[0]);
  const std::vector<uint8_t> over = SerializeCdr(t);
  EXPECT_FALSE(CdrWithinBounds<msg::TrackedObjects>(over.data(), over.size()));
}

}  // namespace
}  // namespace mapunc::dds
