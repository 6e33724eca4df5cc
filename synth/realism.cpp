// Real-frame failure modes added to a generated world (see realism.hpp).
#include "synth/realism.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mapunc::synth {
namespace {

constexpr double kKerbWidthM = 0.25;  // the plain world's kerb band
constexpr double kVergeM = 3.2;       // how far a verge material reaches beyond the kerb

void CheckRange(const char* name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi))
    throw std::invalid_argument(std::string("realism option ") + name + " = " + std::to_string(v) +
                                " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                "]");
}

/// The part of a polyline between arc lengths s0 and s1, sampled every `step` metres.
std::vector<Vec2> SubPolyline(const std::vector<Vec2>& line, double s0, double s1, double step) {
  std::vector<Vec2> out;
  const int n = std::max(1, static_cast<int>(std::ceil((s1 - s0) / step)));
  for (int i = 0; i <= n; ++i) {
    const Pose2 q = PolylinePose(line, s0 + (s1 - s0) * i / n);
    out.emplace_back(q.x, q.y);
  }
  return out;
}

/// The band between lateral offsets a and b (outward positive on `side`) of an edge line.
std::vector<Vec2> EdgeBand(const std::vector<Vec2>& line, int side, double a, double b) {
  std::vector<Vec2> p = OffsetPolyline(line, side * a), q = OffsetPolyline(line, side * b);
  std::reverse(q.begin(), q.end());
  p.insert(p.end(), q.begin(), q.end());
  return p;
}

/// Where a point at height z casts its shadow on the ground, relative to the point's foot.
Vec2 ShadowOffset(double z) {
  const Eigen::Vector3d s = ShadowSunDirection();
  return Vec2(-s.x() / s.z(), -s.y() / s.z()) * z;
}

/// A lumpy blob (a tree crown's shadow): radius varying smoothly with the angle, stretched
/// along the shadow's direction by 1 / sin(elevation) as a low sun stretches a round crown.
std::vector<Vec2> Blob(const Vec2& c, double r, Rng& rng) {
  const Eigen::Vector3d sun = ShadowSunDirection();
  const Vec2 along = Vec2(sun.x(), sun.y()).normalized(), across(-along.y(), along.x());
  const double stretch = 1.0 / sun.z();
  const double p1 = rng.Uniform(0, 2 * kPi), p2 = rng.Uniform(0, 2 * kPi),
               p3 = rng.Uniform(0, 2 * kPi);
  const double a1 = rng.Uniform(0.08, 0.16), a2 = rng.Uniform(0.05, 0.12),
               a3 = rng.Uniform(0.03, 0.08);
  std::vector<Vec2> out;
  constexpr int kN = 28;
  for (int i = 0; i < kN; ++i) {
    const double t = 2 * kPi * i / kN;
    const double k =
        1.0 + a1 * std::sin(2 * t + p1) + a2 * std::sin(3 * t + p2) + a3 * std::sin(5 * t + p3);
    out.push_back(c + r * k * (stretch * std::cos(t) * along + std::sin(t) * across));
  }
  return out;
}

/// Convex hull (Andrew's monotone chain), counter-clockwise.
std::vector<Vec2> Hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

std::array<Vec2, 4> Footprint(const Box& b) {
  const Vec2 c(b.pose.x, b.pose.y), d(std::cos(b.pose.yaw), std::sin(b.pose.yaw));
  const Vec2 n(-d.y(), d.x());
  const double l = b.length_m / 2, w = b.width_m / 2;
  return {c + d * l + n * w, c - d * l + n * w, c - d * l - n * w, c + d * l - n * w};
}

bool InAny(const std::vector<std::vector<Vec2>>& polys, const Vec2& p) {
  for (const auto& poly : polys)
    if (PointInPolygon(poly, p)) return true;
  return false;
}

class RealismBuilder {
 public:
  RealismBuilder(World& w, const RealismOptions& o, Rng& rng) : w_(w), o_(o), rng_(rng) {}

  void Build() {
    // Car parks first: trees, materials and bays avoid them.
    if (o_.car_parks > 0.0)
      for (const RoadEdge& e : w_.road_edges) MaybeCarPark(e);
    if (o_.unpainted_edges > 0.0)
      for (const RoadEdge& e : w_.road_edges) MaybeUnpainted(e);
    if (o_.shadows > 0.0) {
      for (const RoadEdge& e : w_.road_edges) Trees(e);
      for (const Box& b : w_.buildings) {
        std::vector<Vec2> pts;
        for (const Vec2& c : Footprint(b)) {
          pts.push_back(c);
          pts.push_back(c + ShadowOffset(b.height_m));
        }
        w_.shadows.push_back(Hull(pts));
      }
    }
    if (o_.repairs > 0.0)
      for (const RoadEdge& e : w_.road_edges) Repairs(e);
    // Last, so that the draws of everything above are those of a world without them.
    if (o_.striped_kerbs > 0.0)
      for (const RoadEdge& e : w_.road_edges) MaybeStripedKerb(e);
    if (o_.short_dashes > 0.0)
      for (Marking& m : w_.markings) MaybeShortDashes(m);
    if (o_.ladder_crossings > 0.0)
      for (Crossing& c : w_.crossings) c.ladder = rng_.Chance(o_.ladder_crossings);
  }

 private:
  void MaybeCarPark(const RoadEdge& e) {
    const double len = PolylineLength(e.line);
    if (e.junction || len < 40.0 || !rng_.Chance(o_.car_parks)) return;
    const double open = rng_.Uniform(25.0, std::min(50.0, len - 10.0));
    const double s0 = rng_.Uniform(5.0, len - 5.0 - open);
    const double depth = rng_.Uniform(15.0, 22.0);
    const std::vector<Vec2> mouth = SubPolyline(e.line, s0, s0 + open, 1.0);
    const std::vector<Vec2> lot = EdgeBand(mouth, e.side, 0.0, depth);
    w_.surfaces.push_back({lot, Material::kLotAsphalt});
    w_.carpark_areas.push_back(EdgeBand(mouth, e.side, kKerbWidthM, depth));
    // Two rows of bays perpendicular to the road, nose to the lot's far edge and to the aisle.
    for (const double row : {depth - 2.6, kKerbWidthM + 6.5}) {
      if (row < kKerbWidthM + 5.0) continue;
      for (double s = 1.6; s + 1.4 < open; s += 2.7) {
        const Pose2 q = PolylinePose(mouth, s);
        const Vec2 out = e.side * Vec2(-std::sin(q.yaw), std::cos(q.yaw));
        w_.carpark_slots.push_back({Vec2(q.x, q.y) + out * row, out});
      }
    }
    // Buildings standing in the lot go.
    std::vector<Box> kept;
    for (const Box& b : w_.buildings) {
      bool inside = PointInPolygon(lot, Vec2(b.pose.x, b.pose.y));
      for (const Vec2& c : Footprint(b)) inside = inside || PointInPolygon(lot, c);
      if (!inside) kept.push_back(b);
    }
    w_.buildings = kept;
    lots_.push_back(lot);
  }

  void MaybeUnpainted(const RoadEdge& e) {
    if (e.junction || !rng_.Chance(o_.unpainted_edges)) return;
    // The kerb stone flush with the asphalt and as dark; beyond it a material of about the
    // asphalt's brightness: only its colour and grain tell the road's edge.
    w_.surfaces.push_back({EdgeBand(e.line, e.side, 0.0, kKerbWidthM), Material::kFlushKerb});
    Material m = Material::kPavement;
    if (!e.walkway) m = rng_.Chance(0.5) ? Material::kGravel : Material::kDryGrass;
    w_.surfaces.push_back({EdgeBand(e.line, e.side, kKerbWidthM, kKerbWidthM + kVergeM), m});
  }

  // Black blocks on the kerb band, the white ones between them being the kerb's own colour.
  // They go first among the surfaces, so a flush kerb or a car park's asphalt drawn later
  // covers them.
  void MaybeStripedKerb(const RoadEdge& e) {
    if (e.junction || !rng_.Chance(o_.striped_kerbs)) return;
    const double len = PolylineLength(e.line);
    const double block = rng_.Uniform(0.6, 1.0);
    std::vector<Surface> blocks;
    for (double s = rng_.Uniform(0.0, 2.0 * block); s + block < len; s += 2.0 * block)
      blocks.push_back({EdgeBand(SubPolyline(e.line, s, s + block, 0.25), e.side, 0.0, kKerbWidthM),
                        Material::kKerbBlackPaint});
    w_.surfaces.insert(w_.surfaces.begin(), blocks.begin(), blocks.end());
  }

  // Lane lines of short dashes close together (as on the real scene-0061 keyframe's road,
  // whose dashes are about 1 m long): per road piece, as each piece's markings are drawn.
  void MaybeShortDashes(Marking& m) {
    if (m.dash_on_m <= 0.0 || !rng_.Chance(o_.short_dashes)) return;
    m.dash_on_m = rng_.Uniform(1.0, 2.0);
    m.dash_off_m = m.dash_on_m * rng_.Uniform(1.5, 3.0);
  }

  void Trees(const RoadEdge& e) {
    const double len = PolylineLength(e.line);
    if (e.junction) return;
    const double spacing = 100.0 / (12.0 * o_.shadows);
    for (double s = rng_.Uniform(0.0, spacing); s < len; s += spacing * rng_.Uniform(0.6, 1.4)) {
      const Pose2 q = PolylinePose(e.line, s);
      const Vec2 out = e.side * Vec2(-std::sin(q.yaw), std::cos(q.yaw));
      Tree t;
      t.position = Vec2(q.x, q.y) + out * (kKerbWidthM + rng_.Uniform(0.7, 1.8));
      t.crown_radius_m = rng_.Uniform(1.8, 3.6);
      t.crown_bottom_m = rng_.Uniform(2.2, 3.2);
      t.crown_top_m = t.crown_bottom_m + rng_.Uniform(3.0, 6.0);
      if (InAny(lots_, t.position)) continue;
      w_.trees.push_back(t);
      const double z = 0.5 * (t.crown_bottom_m + t.crown_top_m);
      w_.shadows.push_back(Blob(t.position + ShadowOffset(z), t.crown_radius_m, rng_));
      // The trunk's shadow: a thin band from the foot to under the crown.
      const Vec2 a = t.position, b = t.position + ShadowOffset(t.crown_bottom_m);
      const Vec2 n = Vec2(-(b - a).y(), (b - a).x()).normalized() * 0.12;
      w_.shadows.push_back({a + n, b + n, b - n, a - n});
    }
  }

  void Repairs(const RoadEdge& e) {
    const double len = PolylineLength(e.line);
    const int n = static_cast<int>(std::floor(len / 100.0 * o_.repairs + rng_.Uniform()));
    for (int k = 0; k < n; ++k) {
      const double s = rng_.Uniform(0.0, len);
      const Pose2 q = PolylinePose(e.line, s);
      const Vec2 d(std::cos(q.yaw), std::sin(q.yaw));
      const Vec2 in = -e.side * Vec2(-d.y(), d.x());  // into the road
      const Vec2 c = Vec2(q.x, q.y) + in * rng_.Uniform(0.4, 3.5);
      Repair r;
      if (rng_.Chance(0.55)) {  // a patch, its sides along and across the road
        const double a = rng_.Uniform(0.6, 3.0), b = rng_.Uniform(0.4, 1.8);
        r.points = {c + d * a + in * b, c - d * a + in * b, c - d * a - in * b, c + d * a - in * b};
        r.shade = rng_.Chance(0.5) ? -rng_.Range(10, 18) : rng_.Range(10, 18);
      } else {  // a sealed crack: a wandering dark line, mostly along the road
        r.line = true;
        r.width_m = rng_.Uniform(0.04, 0.09);
        r.shade = -rng_.Range(22, 34);
        double heading = q.yaw + (rng_.Chance(0.7) ? 0.0 : kPi / 2) + rng_.Uniform(-0.2, 0.2);
        Vec2 p = c;
        const int steps = rng_.Range(6, 20);
        r.points.push_back(p);
        for (int i = 0; i < steps; ++i) {
          heading += rng_.Uniform(-0.35, 0.35);
          p += 0.6 * Vec2(std::cos(heading), std::sin(heading));
          r.points.push_back(p);
        }
      }
      w_.repairs.push_back(std::move(r));
    }
  }

  World& w_;
  const RealismOptions& o_;
  Rng& rng_;
  std::vector<std::vector<Vec2>> lots_;
};

}  // namespace

void RealismOptions::Validate() const {
  CheckRange("shadows", shadows, 0.0, 1.0);
  CheckRange("paint_wear", paint_wear, 0.0, 1.0);
  CheckRange("repairs", repairs, 0.0, 50.0);
  CheckRange("unpainted_edges", unpainted_edges, 0.0, 1.0);
  CheckRange("striped_kerbs", striped_kerbs, 0.0, 1.0);
  CheckRange("short_dashes", short_dashes, 0.0, 1.0);
  CheckRange("ladder_crossings", ladder_crossings, 0.0, 1.0);
  CheckRange("car_parks", car_parks, 0.0, 1.0);
  CheckRange("parked_fill", parked_fill, 0.0, 1.0);
  CheckRange("parking_shoulders", parking_shoulders, 0.0, 1.0);
  CheckRange("truck_share", truck_share, 0.0, 1.0);
  CheckRange("bus_share", bus_share, 0.0, 1.0 - truck_share);
  CheckRange("parked_large", parked_large, 0.0, 1.0);
  CheckRange("exposure_ev", exposure_ev, 0.0, 2.0);
  CheckRange("white_balance", white_balance, 0.0, 0.5);
  CheckRange("boot_lid", boot_lid, 0.0, 0.3);
  CheckRange("body_pitch_deg", body_pitch_deg, 0.0, 2.0);
  CheckRange("body_heave_m", body_heave_m, 0.0, 0.1);
}

RealismOptions RealisticAmounts() {
  RealismOptions o;
  o.shadows = 0.6;
  o.paint_wear = 0.45;
  o.repairs = 6.0;
  o.unpainted_edges = 0.5;
  o.striped_kerbs = 0.3;
  o.short_dashes = 0.3;
  o.ladder_crossings = 0.5;
  o.car_parks = 0.25;
  o.parked_fill = 0.9;
  o.parking_shoulders = 0.85;
  o.truck_share = 0.18;
  o.bus_share = 0.12;
  o.parked_large = 0.3;
  o.exposure_ev = 0.35;
  o.white_balance = 0.06;
  o.boot_lid = 0.08;
  // Every real rig moves on its suspension (scene-0523's poses: 0.2 degrees
  // about their slow mean); the mapper undoes it from the ego pose.
  o.body_pitch_deg = 0.25;
  o.body_heave_m = 0.02;
  return o;
}

void ApplyRealism(World& world, const RealismOptions& options, Rng& rng) {
  RealismBuilder(world, options, rng).Build();
}

std::vector<std::array<double, 3>> CameraGains(const RealismOptions& options, Rng& rng,
                                               int cameras) {
  std::vector<std::array<double, 3>> gains(cameras, {1.0, 1.0, 1.0});
  if (options.exposure_ev <= 0.0 && options.white_balance <= 0.0) return gains;
  for (auto& g : gains) {
    const double exposure = std::pow(2.0, rng.Uniform(-options.exposure_ev, options.exposure_ev));
    g[0] = exposure * (1.0 + rng.Uniform(-options.white_balance, options.white_balance));
    g[1] = exposure;
    g[2] = exposure * (1.0 + rng.Uniform(-options.white_balance, options.white_balance));
  }
  return gains;
}

Eigen::Vector3d ShadowSunDirection() {
  constexpr double kElevation = 35.0 * kPi / 180.0;
  const double azimuth = std::atan2(0.25, 0.35);  // of the faces' sun (solids.cpp)
  return Eigen::Vector3d(std::cos(kElevation) * std::cos(azimuth),
                         std::cos(kElevation) * std::sin(azimuth), std::sin(kElevation));
}

}  // namespace mapunc::synth
