#include "drive/track_resampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tests/common/scratch_dir.hpp"
#include "tests/drive/nuscenes_fixture.hpp"

namespace mapunc::drive {
namespace {

namespace fs = std::filesystem;

const NuScenesDrive& Fixture() {
  static const NuScenesDrive d = [] {
    const fs::path p = mapunc::testing::FreshScratchDir("fixture");
    testing::WriteNuScenesFixture(p.string());
    return NuScenesDrive::Load(p.string(), "v1.0-fixture");
  }();
  return d;
}

const AgentState* Find(const TrackedObjects& t, uint32_t id) {
  for (const auto& a : t.agents)
    if (a.id == id) return &a;
  return nullptr;
}

uint32_t IdOf(const SceneInfo& s, const std::string& instance) {
  for (const auto& smp : s.samples)
    for (const auto& a : smp.annotations)
      if (a.instance_token == instance) return a.instance_id;
  return 0;
}

TEST(TrackResampler, TicksAt10HzOverTheKeyframes) {
  const SceneInfo& s = Fixture().scenes()[0];
  const TrackResampler r(s);
  ASSERT_EQ(r.TickStamps().size(), 21u);  // 2 s at 10 Hz, both ends
  EXPECT_EQ(r.TickStamps().front(), s.samples.front().stamp_ns());
  EXPECT_EQ(r.TickStamps().back(), s.samples.back().stamp_ns());
  for (size_t i = 1; i < r.TickStamps().size(); ++i)
    EXPECT_EQ(r.TickStamps()[i] - r.TickStamps()[i - 1], 100'000'000);
}

// Stated tolerances (docs/drive.md): on a 30 m circle at 8 m/s with 2 Hz keys,
// Hermite position within 1 cm and velocity within 0.1 m/s; linear (trajdata)
// position within 8 cm (the chord's sagitta) and velocity within 0.6 m/s (a
// chord's direction is off by half the turn between keys).
void CheckCar(InterpolationMethod method, double pos_tol, double vel_tol) {
  const SceneInfo& s = Fixture().scenes()[0];
  ResampleOptions o;
  o.method = method;
  const TrackResampler r(s, o);
  const uint32_t car = IdOf(s, "inst-car");
  double worst_p = 0, worst_v = 0;
  for (int64_t t : r.TickStamps()) {
    const TrackedObjects objs = r.TracksAt(t);
    const AgentState* a = Find(objs, car);
    ASSERT_NE(a, nullptr);
    const double ts = 1e-9 * (t - s.samples[0].stamp_ns());
    const Eigen::Vector3d truth = testing::FixtureTruth::CarPose(ts);
    const Eigen::Vector2d vt = testing::FixtureTruth::CarVelocity(ts);
    worst_p = std::max(worst_p, std::hypot(a->x_m - truth.x(), a->y_m - truth.y()));
    worst_v = std::max(worst_v, std::hypot(a->vx_mps - vt.x(), a->vy_mps - vt.y()));
    EXPECT_NEAR(WrapAngle(a->yaw_rad - truth.z()), 0.0, 1e-3);
    EXPECT_DOUBLE_EQ(a->length_m, 4.5);
    EXPECT_DOUBLE_EQ(a->width_m, 1.9);
    EXPECT_EQ(a->cls, AgentClass::kVehicle);
  }
  EXPECT_LT(worst_p, pos_tol);
  EXPECT_LT(worst_v, vel_tol);
  std::printf("method %d: worst position error %.4f m, velocity error %.4f m/s\n",
              static_cast<int>(method), worst_p, worst_v);
}

TEST(TrackResampler, HermiteWithinToleranceOfTrueMotion) {
  CheckCar(InterpolationMethod::kCubicHermite, 0.01, 0.1);
}

TEST(TrackResampler, LinearWithinToleranceOfTrueMotion) {
  CheckCar(InterpolationMethod::kLinear, 0.08, 0.6);
}

TEST(TrackResampler, TracksAppearAndDisappearWithTheirInstances) {
  const SceneInfo& s = Fixture().scenes()[0];
  const TrackResampler r(s);
  const uint32_t ped = IdOf(s, "inst-ped"), bike = IdOf(s, "inst-bike");
  const int64_t t0 = s.samples[0].stamp_ns();
  int ped_ticks = 0, bike_ticks = 0;
  for (int64_t t : r.TickStamps()) {
    const TrackedObjects o = r.TracksAt(t);
    const double ts = 1e-9 * (t - t0);
    const AgentState* p = Find(o, ped);
    EXPECT_EQ(p != nullptr, ts >= 0.5 - 1e-6 && ts <= 1.5 + 1e-6) << ts;
    if (p) {
      ++ped_ticks;
      EXPECT_NEAR(p->x_m, 5.0 + 1.4 * ts, 1e-6);  // straight constant-speed walk is exact
      EXPECT_NEAR(p->vx_mps, 1.4, 1e-6);
      EXPECT_EQ(p->cls, AgentClass::kPedestrian);
    }
    const AgentState* b = Find(o, bike);
    if (b) {
      ++bike_ticks;
      EXPECT_NEAR(ts, 1.0, 1e-6);
      EXPECT_EQ(b->cls, AgentClass::kCyclist);
    }
    EXPECT_NE(Find(o, IdOf(s, "inst-barrier")), nullptr);
  }
  EXPECT_EQ(ped_ticks, 11);
  EXPECT_EQ(bike_ticks, 1);
}

TEST(TrackResampler, LongAnnotationGapSplitsTheTrack) {
  SceneInfo s;
  const int64_t t0 = 1'600'000'000'000'000'000;
  for (int64_t k = 0; k < 8; ++k) {
    Sample smp;
    smp.timestamp_us = (t0 + k * 500'000'000) / 1000;
    if (k <= 1 || k >= 6) {  // seen at 0.0, 0.5 s; unseen 1.0..2.5 s; seen again at 3.0, 3.5 s
      Annotation a;
      a.instance_id = 7;
      a.cls = AgentClass::kVehicle;
      a.translation = {10.0 * k * 0.5, 0.0, 0.0};
      a.size_wlh = {2, 4, 1.5};
      smp.annotations.push_back(a);
    }
    s.samples.push_back(smp);
  }
  const TrackResampler r(s);
  int present = 0;
  for (int64_t t : r.TickStamps()) {
    const double ts = 1e-9 * (t - t0);
    const TrackedObjects objs = r.TracksAt(t);
    const bool here = Find(objs, 7) != nullptr;
    present += here;
    EXPECT_EQ(here, ts <= 0.5 + 1e-6 || ts >= 3.0 - 1e-6) << ts;
    if (const AgentState* a = Find(objs, 7)) {
      EXPECT_NEAR(a->x_m, 10.0 * ts, 1e-6);
      EXPECT_NEAR(a->vx_mps, 10.0, 1e-6);
    }
  }
  EXPECT_EQ(present, 12);
  ResampleOptions wide;
  wide.max_gap_s = 5.0;  // one run: interpolated across the gap
  const TrackResampler across(s, wide);
  for (int64_t t : across.TickStamps()) {
    const TrackedObjects objs = across.TracksAt(t);
    EXPECT_NE(Find(objs, 7), nullptr);
  }
}

TEST(TrackResampler, EgoStateFromDensePoses) {
  const SceneInfo& s = Fixture().scenes()[0];
  const TrackResampler r(s);
  const int64_t t0 = s.samples[0].stamp_ns();
  for (int64_t t : r.TickStamps()) {
    const EgoState e = r.EgoAt(t);
    const double ts = 1e-9 * (t - t0);
    const Eigen::Vector3d p = testing::FixtureTruth::EgoPose(ts);
    const Eigen::Vector2d v = testing::FixtureTruth::EgoVelocity(ts);
    EXPECT_EQ(e.stamp_ns, t);
    EXPECT_NEAR(e.pose.translation.x(), p.x(), 2e-3);
    EXPECT_NEAR(e.pose.translation.y(), p.y(), 2e-3);
    EXPECT_NEAR(std::hypot(e.vx_mps - v.x(), e.vy_mps - v.y()), 0.0, 0.05);
    EXPECT_NEAR(e.yaw_rate_rps, 0.2, 1e-3);
    // Centripetal acceleration v^2 / R = 2 m/s^2; one-sided windows at the ends are cruder.
    if (ts > 0.15 && ts < 1.85) {
      EXPECT_NEAR(std::hypot(e.ax_mps2, e.ay_mps2), 2.0, 0.1);
    }
  }
}

}  // namespace
}  // namespace mapunc::drive
