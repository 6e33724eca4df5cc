// Typed samples in and out of a bag: the bytes are those the wire carries.
#include "dds/bag_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>

#include "dds/topic_registry.hpp"

namespace mapunc::dds {
namespace {

msg::ProbVectorMap MakeMap(int i) {
  msg::ProbVectorMap m;
  m.header().stamp_ns(1'700'000'000'000'000'000LL + i * 100'000'000LL);
  m.header().frame_id("ego");
  m.header().input_stamps_ns(
      {m.header().stamp_ns() - 30'000'000, m.header().stamp_ns() - 20'000'000});
  m.range_x_m(60.f);
  m.range_y_m(30.f);
  m.class_names({"divider", "ped_crossing", "boundary", "centerline"});
  for (int e = 0; e < 3; ++e) {
    msg::MapElement el;
    el.element_id(static_cast<uint32_t>(e + 10 * i));
    el.class_probabilities({0.7f, 0.1f, 0.1f, 0.1f});
    el.score(0.5f + 0.1f * e);
    el.closed(e == 1);
    for (int v = 0; v < 20; ++v) {
      msg::MapVertex vx;
      vx.x_m(v * 1.5f - 15.f);
      vx.y_m(e * 3.5f + 0.01f * i);
      vx.b_x_m(0.1f + 0.01f * v);
      vx.b_y_m(0.2f);
      el.vertices().push_back(vx);
    }
    m.elements().push_back(el);
  }
  m.valid(true);
  return m;
}

TEST(BagIoTest, SamplesRoundTripThroughABag) {
  const std::string path = ::testing::TempDir() + "/bag_io_" + std::to_string(::getpid()) + ".db3";
  std::vector<msg::ProbVectorMap> maps;
  {
    BagWriter bag(path);
    AddRegisteredTopic(bag, kMapTopic);
    for (int i = 0; i < 12; ++i) {
      maps.push_back(MakeMap(i));
      ASSERT_TRUE(WriteSample(bag, kMapTopic, maps.back(), 1000 + i));
    }
  }
  BagReader bag(path);
  ASSERT_EQ(bag.Topics().size(), 1u);
  EXPECT_EQ(bag.Topics()[0].type, "mapunc::msg::ProbVectorMap");
  int64_t bad = -1;
  const auto read = ReadSamples<msg::ProbVectorMap>(bag, kMapTopic, &bad);
  EXPECT_EQ(bad, 0);
  ASSERT_EQ(read.size(), maps.size());
  for (size_t i = 0; i < maps.size(); ++i) EXPECT_TRUE(read[i] == maps[i]) << "map " << i;
  size_t i = 0;
  bag.ForEach(kMapTopic, [&](const BagMessage& m) {
    EXPECT_EQ(m.source_stamp_ns, maps[i].header().stamp_ns());
    EXPECT_EQ(m.data, SerializeSample(maps[i]));
    ++i;
  });
  std::remove(path.c_str());
}

TEST(BagIoTest, UnregisteredTopicIsRefused) {
  const std::string path =
      ::testing::TempDir() + "/bag_io_u_" + std::to_string(::getpid()) + ".db3";
  BagWriter bag(path);
  EXPECT_THROW(AddRegisteredTopic(bag, "mapunc/not_a_topic"), std::out_of_range);
  std::remove(path.c_str());
}

TEST(BagIoTest, CorruptBytesAreRejectedNotCrashing) {
  std::vector<uint8_t> bytes = SerializeSample(MakeMap(3));
  ASSERT_GT(bytes.size(), 100u);
  msg::ProbVectorMap out;
  EXPECT_TRUE(DeserializeSample(bytes, &out));
  std::vector<uint8_t> truncated(bytes.begin(), bytes.begin() + bytes.size() / 2);
  EXPECT_FALSE(DeserializeSample(truncated, &out));
  EXPECT_FALSE(DeserializeSample({}, &out));
}

}  // namespace
}  // namespace mapunc::dds
