// The renderer's fast paths change speed only: the AVX2 ground sampling gives
// the same bytes as the portable path, and the libjpeg encoder the same bytes
// as cv::imencode at the same quality.
#include "synth/renderer.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "synth/camera_rig.hpp"
#include "synth/jpeg_encoder.hpp"
#include "synth/road_world.hpp"
#include "synth/traffic.hpp"

namespace mapunc::synth {
namespace {

TEST(SynthRenderer, SimdAndPortablePathsGiveTheSameBytesAndJpegMatchesOpenCv) {
  const auto rig = NuScenesRig();
  Rng wr(3, "test/world");
  const World world = GenerateWorld(wr, WorldOptions{});
  Rng tr(3, "test/traffic");
  TrafficOptions to;
  to.duration_s = 4.0;
  const Traffic traffic = SimulateTraffic(world, tr, to);
  Vec2 lo(1e18, 1e18), hi(-1e18, -1e18);
  for (const auto& p : traffic.ego.poses) {
    lo = lo.cwiseMin(Vec2(p.x, p.y));
    hi = hi.cwiseMax(Vec2(p.x, p.y));
  }
  JpegEncoder jpeg(85);
  for (Condition cond : {Condition::kDay, Condition::kNight, Condition::kRain}) {
    RenderOptions fast, portable;
    portable.simd = false;
    const SceneRenderer a(world, cond, 5, rig, lo - Vec2(95, 95), hi + Vec2(95, 95), fast);
    const SceneRenderer b(world, cond, 5, rig, lo - Vec2(95, 95), hi + Vec2(95, 95), portable);
    std::vector<RenderBox> boxes;
    const double ts = 2.0;
    const Pose2 ego = traffic.ego.PoseAt(ts, traffic.dt_s);
    BoxesAt(traffic, ts, ego, std::numeric_limits<double>::infinity(), &boxes);
    for (int c = 0; c < 6; ++c) {
      cv::Mat ia, ib;
      a.Render(c, ego, boxes, 77 + c, ia);
      b.Render(c, ego, boxes, 77 + c, ib);
      ASSERT_EQ(ia.size(), ib.size());
      EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0) << ConditionName(cond) << " camera " << c;
      std::vector<uchar> ref;
      ASSERT_TRUE(cv::imencode(".jpg", ia, ref, {cv::IMWRITE_JPEG_QUALITY, 85}));
      const auto& bytes = jpeg.Encode(ia);
      EXPECT_TRUE(bytes == std::vector<uint8_t>(ref.begin(), ref.end()))
          << ConditionName(cond) << " camera " << c;
    }
  }
}

}  // namespace
}  // namespace mapunc::synth
