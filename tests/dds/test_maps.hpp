// Deterministic maps for the DDS process tests: the writer publishes map i,
// the reader rebuilds map i and compares, so content is checked exactly.
#pragma once

#include <cstdint>
#include <string>

#include "dds/msg_types.hpp"

namespace mapunc::dds::testing {

inline constexpr int64_t kTestMapStampBase = 1'700'000'000'000'000'000;

/// Map number i (i >= 0): a few elements whose values all depend on i.
inline mapunc::msg::ProbVectorMap MakeTestMap(uint32_t i) {
  mapunc::msg::ProbVectorMap m;
  m.header().stamp_ns(kTestMapStampBase + static_cast<int64_t>(i) * 100'000'000);
  m.header().frame_id("ego");
  m.header().input_stamps_ns({m.header().stamp_ns() - 5, m.header().stamp_ns() - 3});
  m.ego_pose().position_m().x(10.0 + i);
  m.ego_pose().position_m().y(-2.0 * i);
  m.ego_pose().orientation().w(1.0);
  m.range_x_m(60.0f);
  m.range_y_m(30.0f);
  m.class_names({"divider", "ped_crossing", "boundary", "centerline"});
  const uint32_t n_elements = 1 + i % 5;
  for (uint32_t e = 0; e < n_elements; ++e) {
    mapunc::msg::MapElement el;
    el.element_id(i * 100 + e);
    el.class_probabilities({0.7f, 0.1f, 0.1f, 0.1f});
    el.score(0.5f + 0.01f * e);
    el.closed(e % 2 == 1);
    for (uint32_t v = 0; v < 20; ++v) {
      mapunc::msg::MapVertex vx;
      vx.x_m(static_cast<float>(i) + 0.5f * v);
      vx.y_m(static_cast<float>(e) - 0.25f * v);
      vx.b_x_m(0.1f + 0.01f * v);
      vx.b_y_m(0.2f + 0.01f * e);
      el.vertices().push_back(vx);
    }
    m.elements().push_back(el);
  }
  m.valid(true);
  return m;
}

/// Which test map a received sample is (from its stamp); -1 if none.
inline int64_t TestMapIndex(const mapunc::msg::ProbVectorMap& m) {
  const int64_t d = m.header().stamp_ns() - kTestMapStampBase;
  if (d < 0 || d % 100'000'000 != 0) return -1;
  return d / 100'000'000;
}

/// True if `got` carries exactly the content of test map i (header fields the
/// writer fills, publish time / seq / producer, are not compared).
inline bool SameContentAsTestMap(const mapunc::msg::ProbVectorMap& got, uint32_t i) {
  mapunc::msg::ProbVectorMap want = MakeTestMap(i);
  want.header(got.header());  // header filled by the writer
  return got == want && got.header().stamp_ns() == MakeTestMap(i).header().stamp_ns() &&
         got.header().input_stamps_ns() == MakeTestMap(i).header().input_stamps_ns();
}

}  // namespace mapunc::dds::testing
