// The failure modes of real frames, as the generator draws them: each changes the images the
// way it should and nowhere else, by the amount asked for, and the plain amounts change
// nothing.
#include "synth/realism.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "synth/camera_rig.hpp"
#include "synth/ground_texture.hpp"
#include "synth/renderer.hpp"
#include "synth/traffic.hpp"

namespace mapunc::synth {
namespace {

World PlainWorld(uint64_t seed) {
  Rng wr(seed, "test/world");
  return GenerateWorld(wr, WorldOptions{});
}

World WithRealism(uint64_t seed, const RealismOptions& o) {
  World w = PlainWorld(seed);
  Rng rr(seed, "test/realism");
  ApplyRealism(w, o, rr);
  return w;
}

/// 120 m x 120 m around the main road, 60 m from its start.
struct Area {
  Vec2 lo, hi;
};
Area AreaOf(const World& w) {
  const Pose2 q = PolylinePose(w.main_reference, 60.0);
  return {Vec2(q.x - 60, q.y - 60), Vec2(q.x + 60, q.y + 60)};
}

GroundTexture Ground(const World& w, const Area& a, double wear = 0.0) {
  GroundTexture tex(a.lo, a.hi, 0.06);
  Rng rng(9, "ground");
  tex.DrawWorld(w, rng, wear, 9);
  return tex;
}

/// The ground textures of a plain world and of the same world with a failure mode, over
/// the same area.
struct GroundPair {
  GroundTexture plain, with;
};
GroundPair Grounds(const World& plain, const World& with) {
  const Area a = AreaOf(plain);
  return {Ground(plain, a), Ground(with, a)};
}

/// The texel of a world point, or (-1, -1) outside.
cv::Point Texel(const GroundTexture& tex, const Vec2& p) {
  const Eigen::Vector3d t = tex.WorldFromTexel().inverse() * Eigen::Vector3d(p.x(), p.y(), 1.0);
  const cv::Point q(static_cast<int>(std::floor(t.x())), static_cast<int>(std::floor(t.y())));
  if (q.x < 0 || q.y < 0 || q.x >= tex.Image().cols || q.y >= tex.Image().rows) return {-1, -1};
  return q;
}

double Luma(const cv::Mat& img, const cv::Point& q) {
  const cv::Vec3b c = img.at<cv::Vec3b>(q);
  return 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2];
}

bool OnRoad(const World& w, const Vec2& p) {
  for (const auto& s : w.segments)
    if (PointInPolygon(s.polygon, p)) return true;
  return false;
}

TEST(SynthRealism, PlainAmountsAddNothingAndExposeEveryCameraAlike) {
  const World plain = PlainWorld(4);
  const World same = WithRealism(4, RealismOptions{});
  EXPECT_TRUE(same.surfaces.empty() && same.trees.empty() && same.shadows.empty() &&
              same.repairs.empty() && same.carpark_areas.empty() && same.carpark_slots.empty());
  EXPECT_EQ(same.buildings.size(), plain.buildings.size());
  Rng rng(1, "gains");
  for (const auto& g : CameraGains(RealismOptions{}, rng, kNumCameras))
    EXPECT_TRUE(g[0] == 1.0 && g[1] == 1.0 && g[2] == 1.0);
}

TEST(SynthRealism, AShadowHalvesTheRoadUnderItAndLeavesTheSunlitGroundAsItWas) {
  RealismOptions o;
  o.shadows = 1.0;
  const World plain = PlainWorld(4), shaded = WithRealism(4, o);
  ASSERT_FALSE(shaded.shadows.empty());
  const Area a = AreaOf(plain);
  const GroundTexture lit = Ground(plain, a);
  GroundTexture dark = Ground(shaded, a);
  dark.ApplyShadows(shaded, 0.5);
  // Where the texture changed, a shadow lies (within its soft edge).
  cv::Mat mask(lit.Image().size(), CV_8UC1, cv::Scalar(0));
  for (const auto& poly : shaded.shadows) {
    std::vector<cv::Point> pts;
    for (const auto& p : poly) {
      const Eigen::Vector3d t = lit.WorldFromTexel().inverse() * Eigen::Vector3d(p.x(), p.y(), 1.0);
      pts.emplace_back(static_cast<int>(std::lround(t.x())), static_cast<int>(std::lround(t.y())));
    }
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255));
  }
  cv::dilate(mask, mask, cv::Mat(), cv::Point(-1, -1), 4);
  cv::Mat changed;
  cv::absdiff(lit.Image(), dark.Image(), changed);
  cv::cvtColor(changed, changed, cv::COLOR_BGR2GRAY);
  cv::Mat outside = (changed > 0) & (mask == 0);
  EXPECT_EQ(cv::countNonZero(outside), 0) << "ground changed away from every shadow";
  EXPECT_GT(cv::countNonZero(changed > 0), 1000);
  // Inside a tree's shadow on the road the asphalt keeps half its brightness.
  int road_texels = 0;
  for (const auto& poly : shaded.shadows) {
    if (poly.size() < 20) continue;  // crown blobs (trunk bands and building hulls are smaller)
    Vec2 c = Vec2::Zero();
    for (const auto& p : poly) c += p;
    c /= static_cast<double>(poly.size());
    if (!OnRoad(plain, c)) continue;
    const cv::Point q = Texel(lit, c);
    if (q.x < 0) continue;
    EXPECT_NEAR(Luma(dark.Image(), q), 0.5 * Luma(lit.Image(), q), 1.5);
    ++road_texels;
  }
  EXPECT_GT(road_texels, 2) << "no tree shadow reaches the road";
}

TEST(SynthRealism, ShadowsFallByDayFaintlyInRainAndNotAtNight) {
  RealismOptions o;
  o.shadows = 1.0;
  const World plain = PlainWorld(4), shaded = WithRealism(4, o);
  const Area a = AreaOf(plain);
  const auto rig = NuScenesRig();
  RenderOptions ro;
  ro.sensor_noise = false;
  double diff[3];
  int k = 0;
  for (Condition c : {Condition::kDay, Condition::kRain, Condition::kNight}) {
    const SceneRenderer p(plain, c, 3, rig, a.lo, a.hi, ro), s(shaded, c, 3, rig, a.lo, a.hi, ro);
    cv::Mat d;
    cv::absdiff(p.GroundImage(), s.GroundImage(), d);
    diff[k++] = cv::sum(d)[1];
  }
  EXPECT_GT(diff[0], 2.0 * diff[1]);
  EXPECT_GT(diff[1], 0.0);
  EXPECT_EQ(diff[2], 0.0);
}

TEST(SynthRealism, WornPaintLowersTheMarkingContrastByAboutTheConfiguredShare) {
  const World w = PlainWorld(5);
  const Area a = AreaOf(w);
  const GroundTexture crisp = Ground(w, a, 0.0), worn = Ground(w, a, 0.5);
  double paint_crisp = 0, paint_worn = 0, asphalt = 0;
  int n = 0;
  for (const auto& m : w.markings) {
    if (m.paint != Paint::kYellow) continue;  // the solid centre lines
    const double len = PolylineLength(m.line);
    for (double s = 0.5; s < len; s += 0.5) {
      const Pose2 q = PolylinePose(m.line, s);
      const Vec2 p(q.x, q.y), side = 0.9 * Vec2(-std::sin(q.yaw), std::cos(q.yaw));
      const cv::Point on = Texel(crisp, p), off = Texel(crisp, p + side);
      if (on.x < 0 || off.x < 0 || !OnRoad(w, p + side)) continue;
      paint_crisp += Luma(crisp.Image(), on);
      paint_worn += Luma(worn.Image(), on);
      asphalt += Luma(crisp.Image(), off);
      ++n;
    }
  }
  ASSERT_GT(n, 100);
  const double contrast_crisp = (paint_crisp - asphalt) / n,
               contrast_worn = (paint_worn - asphalt) / n;
  EXPECT_GT(contrast_crisp, 60.0);
  EXPECT_NEAR(contrast_worn / contrast_crisp, 0.5, 0.12);
  // Off the paint nothing changed.
  cv::Mat d;
  cv::absdiff(crisp.Image(), worn.Image(), d);
  const Pose2 q = PolylinePose(w.main_reference, 60.0);
  EXPECT_EQ(cv::norm(d(cv::Rect(Texel(crisp, Vec2(q.x, q.y) + Vec2(30, 30)), cv::Size(2, 2))),
                     cv::NORM_INF),
            0.0);
}

TEST(SynthRealism, AnUnpaintedKerbIsAboutAsDarkAsTheAsphaltWhereAPlainKerbIsBright) {
  RealismOptions o;
  o.unpainted_edges = 1.0;
  const World plain = PlainWorld(6), flush = WithRealism(6, o);
  const auto [tp, tf] = Grounds(plain, flush);
  int n = 0;
  double kerb_plain = 0, kerb_flush = 0, verge_flush = 0, road = 0;
  for (const RoadEdge& e : plain.road_edges) {
    if (e.junction) continue;
    const double len = PolylineLength(e.line);
    for (double s = 2.0; s < len - 2.0; s += 2.0) {
      const Pose2 q = PolylinePose(e.line, s);
      const Vec2 out = e.side * Vec2(-std::sin(q.yaw), std::cos(q.yaw));
      const Vec2 p(q.x, q.y);
      const cv::Point k = Texel(tp, p + 0.12 * out), v = Texel(tp, p + 1.5 * out),
                      r = Texel(tp, p - 0.5 * out);
      if (k.x < 0 || v.x < 0 || r.x < 0) continue;
      if (OnRoad(plain, p + 0.12 * out)) continue;  // a junction mouth or another road
      kerb_plain += Luma(tp.Image(), k);
      kerb_flush += Luma(tf.Image(), k);
      verge_flush += Luma(tf.Image(), v);
      road += Luma(tf.Image(), r);
      ++n;
    }
  }
  ASSERT_GT(n, 50);
  EXPECT_GT((kerb_plain - road) / n, 100.0);
  EXPECT_LT(std::abs(kerb_flush - road) / n, 25.0);
  EXPECT_LT(std::abs(verge_flush - road) / n, 25.0);
}

// Along a striped kerb the stone alternates between black paint (darker than the asphalt)
// and its own bright white, in blocks of 0.6-1 m; the road beside it is untouched.
TEST(SynthRealism, AStripedKerbAlternatesBlackAndWhiteBlocksAlongTheRoad) {
  RealismOptions o;
  o.striped_kerbs = 1.0;
  const World plain = PlainWorld(6), striped = WithRealism(6, o);
  const auto [tp, ts] = Grounds(plain, striped);
  int edges = 0, dark = 0, bright = 0, runs = 0, samples = 0;
  double road_change = 0;
  for (const RoadEdge& e : plain.road_edges) {
    if (e.junction) continue;
    ++edges;
    int dark_run = 0;  // samples in a row: a block, not a texel at a block's edge
    const double len = PolylineLength(e.line);
    for (double s = 2.0; s < len - 2.0; s += 0.1) {
      const Pose2 q = PolylinePose(e.line, s);
      const Vec2 out = e.side * Vec2(-std::sin(q.yaw), std::cos(q.yaw));
      const Vec2 p(q.x, q.y);
      const cv::Point k = Texel(ts, p + 0.12 * out), r = Texel(ts, p - 0.5 * out);
      if (k.x < 0 || r.x < 0 || OnRoad(plain, p + 0.12 * out)) continue;
      const double road = Luma(ts.Image(), r);
      const bool is_dark = Luma(ts.Image(), k) < road - 20.0;
      dark += is_dark;
      bright += Luma(ts.Image(), k) > road + 60.0;
      dark_run = is_dark ? dark_run + 1 : 0;
      runs += dark_run == 3;
      road_change += std::abs(road - Luma(tp.Image(), r));
      ++samples;
    }
  }
  ASSERT_GT(edges, 2);
  ASSERT_GT(samples, 1000);
  // About half of the kerb black, half white, in blocks: a run of black every 1.2-2 m.
  EXPECT_NEAR(static_cast<double>(dark) / samples, 0.5, 0.1);
  EXPECT_NEAR(static_cast<double>(bright) / samples, 0.5, 0.1);
  const double metres = samples * 0.1;
  EXPECT_GT(runs, metres / 2.2);
  EXPECT_LT(runs, metres / 1.1);
  EXPECT_LT(road_change / samples, 1.0);
}

TEST(SynthRealism, ALadderCrossingHasRailsAlongItsEdgesAndThinRungsBetween) {
  RealismOptions o;
  o.ladder_crossings = 1.0;
  const World plain = PlainWorld(6), ladders = WithRealism(6, o);
  ASSERT_EQ(plain.crossings.size(), ladders.crossings.size());
  const auto [tp, tl] = Grounds(plain, ladders);
  int checked = 0;
  for (size_t i = 0; i < ladders.crossings.size(); ++i) {
    const Crossing& c = ladders.crossings[i];
    ASSERT_TRUE(c.ladder);
    EXPECT_EQ(c.corners, plain.crossings[i].corners);  // the map's polygon is the same
    const Vec2 a = c.corners[0], b = c.corners[1], across = c.corners[2] - c.corners[1];
    const Vec2 along = (b - a).normalized();
    const double depth = (b - a).norm(), width = across.norm();
    // Along the middle of each rail (0.15 m in from the edge) paint all the way across;
    // along the middle between the rails paint only where a rung is: 0.3 m in 1.2 m.
    int rail = 0, rail_n = 0, middle = 0, middle_n = 0;
    for (double t = 0.5; t < width - 0.5; t += 0.05) {
      const Vec2 w = across / width * t;
      for (const Vec2& p : {Vec2(a + along * 0.15 + w), Vec2(b - along * 0.15 + w)}) {
        const cv::Point q = Texel(tl, p);
        if (q.x < 0) continue;
        ++rail_n;
        rail += Luma(tl.Image(), q) > 150.0;
      }
      const cv::Point q = Texel(tl, a + along * (0.5 * depth) + w);
      if (q.x < 0) continue;
      ++middle_n;
      middle += Luma(tl.Image(), q) > 150.0;
    }
    if (rail_n < 50 || middle_n < 50) continue;
    ++checked;
    EXPECT_GT(static_cast<double>(rail) / rail_n, 0.95);
    // 0.25 painted, and a texel more at each rung's edge; a zebra's stripes paint half.
    EXPECT_GT(static_cast<double>(middle) / middle_n, 0.2);
    EXPECT_LT(static_cast<double>(middle) / middle_n, 0.4);
  }
  EXPECT_GT(checked, 0);
}

// Short dashes change the dash pattern of dashed lane lines, piece by piece, and nothing
// else: solid lines stay solid and every line stays where it was.
TEST(SynthRealism, ShortDashesShortenTheDashesOfDashedLaneLinesOnly) {
  int lane_lines = 0, shortened_at_half = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    RealismOptions o;
    o.short_dashes = 1.0;
    const World plain = PlainWorld(seed), dashed = WithRealism(seed, o);
    o.short_dashes = 0.5;
    const World half = WithRealism(seed, o);
    ASSERT_EQ(plain.markings.size(), dashed.markings.size());
    for (size_t k = 0; k < plain.markings.size(); ++k) {
      const Marking &a = plain.markings[k], &b = dashed.markings[k];
      ASSERT_EQ(a.line.size(), b.line.size());
      for (size_t i = 0; i < a.line.size(); ++i) EXPECT_EQ((a.line[i] - b.line[i]).norm(), 0.0);
      EXPECT_EQ(a.width_m, b.width_m);
      if (a.dash_on_m <= 0.0) {
        EXPECT_EQ(b.dash_on_m, a.dash_on_m);
        continue;
      }
      ++lane_lines;
      EXPECT_GE(b.dash_on_m, 1.0);
      EXPECT_LE(b.dash_on_m, 2.0);
      EXPECT_GE(b.dash_off_m / b.dash_on_m, 1.5);
      EXPECT_LE(b.dash_off_m / b.dash_on_m, 3.0);
      shortened_at_half += half.markings[k].dash_on_m != a.dash_on_m;
    }
  }
  ASSERT_GT(lane_lines, 20);
  // At half the share, about half of them.
  EXPECT_NEAR(static_cast<double>(shortened_at_half) / lane_lines, 0.5, 0.2);
}

TEST(SynthRealism, CarParksOpenOntoTheRoadWithoutBuildingsAndFillWithParkedCars) {
  RealismOptions o;
  o.car_parks = 1.0;
  int lots = 0, parked_in_lots = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const World w = WithRealism(seed, o);
    lots += static_cast<int>(w.carpark_areas.size());
    for (const auto& b : w.buildings)
      for (const auto& lot : w.carpark_areas)
        EXPECT_FALSE(PointInPolygon(lot, Vec2(b.pose.x, b.pose.y)));
    Rng tr(seed, "test/traffic");
    TrafficOptions to;
    to.duration_s = 1.0;
    to.parked_fill = 1.0;
    const Traffic t = SimulateTraffic(w, tr, to);
    for (const auto& a : t.agents) {
      if (!a.parked) continue;
      for (const auto& lot : w.carpark_areas)
        parked_in_lots += PointInPolygon(lot, Vec2(a.poses[0].x, a.poses[0].y));
    }
  }
  EXPECT_GT(lots, 3);
  EXPECT_GT(parked_in_lots, 5 * lots);
}

TEST(SynthRealism, TruckAndBusSharesFollowTheOptions) {
  auto large_share = [](double trucks, double buses) {
    int large = 0, moving = 0;
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      const World w = PlainWorld(seed);
      Rng tr(seed, "test/traffic");
      TrafficOptions to;
      to.duration_s = 10.0;
      to.truck_share = trucks;
      to.bus_share = buses;
      for (const auto& a : SimulateTraffic(w, tr, to).agents) {
        if (a.parked || a.kind == AgentKind::kPedestrian) continue;
        ++moving;
        large += a.kind == AgentKind::kTruck || a.kind == AgentKind::kBus;
      }
    }
    return static_cast<double>(large) / moving;
  };
  EXPECT_LT(large_share(0.08, 0.04), 0.25);
  EXPECT_GT(large_share(0.35, 0.25), 0.45);
}

TEST(SynthRealism, CamerasExposeByTheConfiguredGains) {
  RealismOptions o;
  o.exposure_ev = 0.5;
  o.white_balance = 0.08;
  Rng rng(2, "gains");
  const auto gains = CameraGains(o, rng, kNumCameras);
  double lo = 1e9, hi = 0;
  for (const auto& g : gains) {
    EXPECT_GE(g[1], std::pow(2.0, -0.5) - 1e-12);
    EXPECT_LE(g[1], std::pow(2.0, 0.5) + 1e-12);
    EXPECT_NEAR(g[0] / g[1], 1.0, 0.08 + 1e-12);
    EXPECT_NEAR(g[2] / g[1], 1.0, 0.08 + 1e-12);
    lo = std::min(lo, g[1]), hi = std::max(hi, g[1]);
  }
  EXPECT_GT(hi / lo, 1.15) << "the cameras hardly differ";
  // Rendered: every channel of every camera scales by its gain (unsaturated pixels).
  const World w = PlainWorld(3);
  const Area a = AreaOf(w);
  const auto rig = NuScenesRig();
  RenderOptions plain_opt, gain_opt;
  plain_opt.sensor_noise = gain_opt.sensor_noise = false;
  gain_opt.camera_gains = gains;
  const SceneRenderer plain(w, Condition::kDay, 3, rig, a.lo, a.hi, plain_opt);
  const SceneRenderer exposed(w, Condition::kDay, 3, rig, a.lo, a.hi, gain_opt);
  const Pose2 q = PolylinePose(w.main_reference, 60.0);
  const std::vector<RenderBox> none;
  for (int c = 0; c < kNumCameras; ++c) {
    cv::Mat ip, ie;
    plain.Render(c, q, none, 1, ip);
    exposed.Render(c, q, none, 1, ie);
    for (int ch = 0; ch < 3; ++ch) {
      double sp = 0, se = 0;
      for (int y = 0; y < ip.rows; y += 3)
        for (int x = 0; x < ip.cols; x += 3) {
          const int v = ip.at<cv::Vec3b>(y, x)[ch];
          if (v < 10 || v * gains[c][ch] > 250) continue;
          sp += v;
          se += ie.at<cv::Vec3b>(y, x)[ch];
        }
      ASSERT_GT(sp, 0);
      EXPECT_NEAR(se / sp, gains[c][ch], 0.01) << "camera " << c << " channel " << ch;
    }
  }
}

}  // namespace
}  // namespace mapunc::synth
