#include "mapping/streaming_memory.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/shipped_config.hpp"

namespace mapunc::mapping {
namespace {

using mapunc::testing::ShippedMapperOptions;

// A straight divider at lateral y (ego frame), 20 vertices, isotropic b.
VectorElement Line(double y, double b, double x0 = -20, double x1 = 20) {
  VectorElement e;
  e.element.class_probs = {0.9, 0.03, 0.04, 0.03};
  e.element.score = 0.8;
  for (int i = 0; i < 20; ++i) {
    MapVertex v;
    v.x = x0 + (x1 - x0) * i / 19.0;
    v.y = y;
    e.element.vertices.push_back(v);
    e.cov.push_back(2 * b * b * Eigen::Matrix2d::Identity());
  }
  UpdateScales(&e, ShippedMapperOptions().uncertainty);
  return e;
}

double MeanB(const VectorElement& e) {
  double s = 0;
  for (const auto& v : e.element.vertices) s += v.b_y;
  return s / e.element.vertices.size();
}

TEST(StreamingMemory, RepeatedObservationsOfAStaticSceneLowerB) {
  StreamingOptions so = ShippedMapperOptions().streaming;
  StreamingMemory mem(so, ShippedMapperOptions().uncertainty, 60, 30);
  // The ego drives 1 m per frame along a straight divider at global y = 2.
  std::vector<double> b;
  uint32_t id = 0;
  for (int k = 0; k < 6; ++k) {
    const Pose2 ego{1.0 * k, 0.0, 0.0};
    auto out = mem.Fuse({Line(2.0, 0.3)}, ego);
    ASSERT_EQ(out.size(), 1u);
    if (k == 0) id = out[0].element.id;
    EXPECT_EQ(out[0].element.id, id);  // tracked as the same element
    b.push_back(MeanB(out[0]));
    EXPECT_NEAR(out[0].element.vertices[10].y, 2.0, 1e-6);
  }
  for (size_t k = 1; k < b.size(); ++k) EXPECT_LT(b[k], b[k - 1]);
  EXPECT_LT(b.back(), 0.8 * b.front());
  // Correlated frames: never below what independent fusion of six frames gives.
  EXPECT_GT(b.back(), b.front() / std::sqrt(6.0));
}

TEST(StreamingMemory, TurnedOffEveryFrameStandsAlone) {
  StreamingOptions so = ShippedMapperOptions().streaming;
  so.enabled = false;
  StreamingMemory mem(so, ShippedMapperOptions().uncertainty, 60, 30);
  const double b0 = MeanB(mem.Fuse({Line(2.0, 0.3)}, {0, 0, 0})[0]);
  for (int k = 1; k < 4; ++k) {
    const auto out = mem.Fuse({Line(2.0, 0.3)}, {1.0 * k, 0, 0});
    EXPECT_NEAR(MeanB(out[0]), b0, 1e-12);
  }
}

TEST(StreamingMemory, UnseenElementIsCarriedWarpedWithGrowingBThenForgotten) {
  StreamingOptions so = ShippedMapperOptions().streaming;
  so.max_unseen_frames = 2;
  StreamingMemory mem(so, ShippedMapperOptions().uncertainty, 60, 30);
  mem.Fuse({Line(2.0, 0.2, -10, 10)}, {0, 0, 0});
  // The ego turns by 90 degrees in place: the line (global y = 2, along x)
  // now lies along the ego's y axis at ego x = 2.
  auto out = mem.Fuse({}, {0, 0, kPi / 2});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].element.vertices[0].x, 2.0, 1e-9);
  EXPECT_NEAR(out[0].element.vertices[0].y, 10.0, 1e-9);
  // Rotating swaps the per-axis spread; process noise adds to it.
  EXPECT_GT(out[0].element.vertices[0].b_x, 0.2);
  EXPECT_LT(out[0].element.score, 0.8);
  out = mem.Fuse({}, {0, 0, kPi / 2});
  ASSERT_EQ(out.size(), 1u);
  out = mem.Fuse({}, {0, 0, kPi / 2});
  EXPECT_TRUE(out.empty());
}

TEST(StreamingMemory, DifferentClassesAreNotFused) {
  StreamingMemory mem(ShippedMapperOptions().streaming, ShippedMapperOptions().uncertainty, 60, 30);
  mem.Fuse({Line(2.0, 0.3)}, {0, 0, 0});
  VectorElement boundary = Line(2.0, 0.3);
  boundary.element.class_probs = {0.03, 0.03, 0.9, 0.04};
  const auto out = mem.Fuse({boundary}, {0, 0, 0});
  // The new boundary keeps its b; the remembered divider is carried separately.
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(MeanB(out[0]), 0.3, 1e-9);
  EXPECT_NE(out[0].element.id, out[1].element.id);
}

}  // namespace
}  // namespace mapunc::mapping

namespace mapunc::mapping {
namespace {

TEST(StreamingMemory, ScoreRisesWithConfirmingFramesWhileOneOffsStayLow) {
  StreamingOptions so = ShippedMapperOptions().streaming;
  so.confirm_frames = 3;
  StreamingMemory mem(so, ShippedMapperOptions().uncertainty, 60, 30);
  std::vector<double> kept, one_off;
  for (int k = 0; k < 4; ++k) {
    // A divider that stays at global y = 2, and one that appears somewhere new each frame
    // (a smear's edge turning with the camera).
    const auto out = mem.Fuse({Line(2.0, 0.3), Line(-4.0 - 3.0 * k, 0.3, -5, 5)}, {1.0 * k, 0, 0});
    for (const auto& e : out) {
      if (std::abs(e.element.vertices[10].y - 2.0) < 0.1) kept.push_back(e.element.score);
      if (std::abs(e.element.vertices[10].y - (-4.0 - 3.0 * k)) < 0.1)
        one_off.push_back(e.element.score);
    }
  }
  ASSERT_EQ(kept.size(), 4u);
  ASSERT_EQ(one_off.size(), 4u);
  EXPECT_NEAR(kept[0], 0.8 * 1.5 / 3.5, 1e-9);
  EXPECT_LT(kept[0], kept[1]);
  EXPECT_LT(kept[1], kept[2]);
  EXPECT_NEAR(kept[2], 0.8, 1e-9);  // the measured score once confirmed three times
  EXPECT_NEAR(kept[3], 0.8, 1e-9);
  for (double s : one_off) EXPECT_NEAR(s, 0.8 * 1.5 / 3.5, 1e-9);
}

}  // namespace
}  // namespace mapunc::mapping
