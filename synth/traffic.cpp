// Traffic simulation of a generated scene (see traffic.hpp).
//
// Vehicles follow a lane path with the Intelligent Driver Model towards the
// nearest obstacle on their path (vehicles ahead, pedestrians on a crossing,
// stop lines). Side roads stop and wait until the junction is free and no
// main-road vehicle is close; all-way-stop junctions make everyone stop.
// Every step uses the previous step's states of all agents, so the result does
// not depend on update order.
#include "synth/traffic.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::synth {
namespace {

constexpr double kDt = 0.05;

struct Path {
  std::vector<Vec2> pts;
  std::vector<double> cum;
  std::vector<double> v_limit;  // curvature speed limit per point

  void Finish() {
    std::vector<Vec2> clean;
    for (const auto& p : pts)
      if (clean.empty() || (p - clean.back()).norm() > 0.05) clean.push_back(p);
    pts = clean;
    cum.assign(pts.size(), 0.0);
    for (size_t i = 1; i < pts.size(); ++i) cum[i] = cum[i - 1] + (pts[i] - pts[i - 1]).norm();
    v_limit.assign(pts.size(), 30.0);
    for (size_t i = 2; i + 2 < pts.size(); ++i) {
      const Vec2 a = pts[i] - pts[i - 2], b = pts[i + 2] - pts[i];
      const double dh = std::abs(WrapAngle(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x())));
      const double ds = 0.5 * (a.norm() + b.norm());
      const double kappa = dh / std::max(ds, 1e-3);
      if (kappa > 1e-4) v_limit[i] = std::sqrt(2.2 / kappa);
    }
  }
  double Length() const { return cum.empty() ? 0.0 : cum.back(); }
  size_t Index(double s) const {
    auto it = std::upper_bound(cum.begin(), cum.end(), s);
    size_t i = static_cast<size_t>(std::max<long>(1, it - cum.begin()));
    return std::min(i, pts.size() - 1);
  }
  Vec2 Point(double s) const {
    s = std::clamp(s, 0.0, Length());
    const size_t i = Index(s);
    const double len = cum[i] - cum[i - 1];
    const double f = len > 1e-9 ? (s - cum[i - 1]) / len : 0.0;
    return pts[i - 1] + f * (pts[i] - pts[i - 1]);
  }
  Pose2 PoseAt(double s) const {
    s = std::clamp(s, 0.0, Length());
    const Vec2 p = Point(s);
    // Heading from a chord around s: smooth on dense curves and lane changes.
    const Vec2 a = Point(s - 1.0), b = Point(s + 1.0);
    const Vec2 d = b - a;
    return {p.x(), p.y(), std::atan2(d.y(), d.x())};
  }
  double LimitAt(double s) const { return v_limit[Index(std::clamp(s, 0.0, Length()))]; }
};

struct Stop {
  double s = 0.0;  // front-bumper position to stop at
  int junction = -1;
  double wait_s = 1.5;
  double waited_s = 0.0;
  double ready_since = -1.0;  // time the mandatory wait was over (first come, first served)
  bool priority = false;      // main road at a yield junction: no stop, entry point only
  bool done = false;
};

struct Agent {
  AgentTrack track;
  Path path;
  std::vector<Stop> stops;
  bool vehicle = true;
  bool alive = false;
  int spawn_step = 0;
  double s = 0.0, v = 0.0;
  double v_base = 10.0, v0 = 10.0;
  double next_change_t = 5.0;
  // Pedestrians: pauses at given path positions.
  std::vector<std::pair<double, double>> pauses;  // (s, duration)
  size_t next_pause = 0;
  double pause_left = 0.0;
  Pose2 pose;
};

const std::array<std::array<unsigned char, 3>, 10> kCarColors = {{{{30, 30, 200}},
                                                                  {{200, 200, 200}},
                                                                  {{40, 40, 40}},
                                                                  {{235, 235, 235}},
                                                                  {{150, 90, 30}},
                                                                  {{60, 120, 60}},
                                                                  {{120, 120, 125}},
                                                                  {{20, 140, 230}},
                                                                  {{90, 40, 120}},
                                                                  {{170, 160, 150}}}};

void SetVehicleBody(Agent& a, Rng& rng, bool allow_large, double trucks, double buses) {
  const double u = rng.Uniform();
  AgentTrack& t = a.track;
  if (allow_large && u < trucks) {
    t.kind = AgentKind::kTruck;
    t.category = "vehicle.truck";
    t.length_m = rng.Uniform(6.5, 8.5);
    t.width_m = rng.Uniform(2.3, 2.5);
    t.height_m = rng.Uniform(2.8, 3.4);
  } else if (allow_large && u < trucks + buses) {
    t.kind = AgentKind::kBus;
    t.category = "vehicle.bus.rigid";
    t.length_m = rng.Uniform(10.5, 12.0);
    t.width_m = 2.55;
    t.height_m = 3.2;
  } else {
    t.kind = AgentKind::kCar;
    t.category = "vehicle.car";
    t.length_m = rng.Uniform(4.0, 4.9);
    t.width_m = rng.Uniform(1.7, 1.95);
    t.height_m = rng.Uniform(1.4, 1.75);
  }
  t.bgr = kCarColors[rng.Int(static_cast<int>(kCarColors.size()))];
  if (t.kind == AgentKind::kBus) t.bgr = {{40, 160, 220}};
}

class Simulator {
 public:
  Simulator(const World& w, Rng& rng, const TrafficOptions& o) : w_(w), rng_(rng), opt_(o) {
    n_steps_ = static_cast<int>(std::llround(o.duration_s / kDt)) + 1;
    for (const auto& sg : w_.segments) {
      std::array<double, 4> bb{1e18, 1e18, -1e18, -1e18};
      for (const auto& p : sg.polygon) {
        bb[0] = std::min(bb[0], p.x() - 0.3), bb[1] = std::min(bb[1], p.y() - 0.3);
        bb[2] = std::max(bb[2], p.x() + 0.3), bb[3] = std::max(bb[3], p.y() + 0.3);
      }
      seg_boxes_.push_back(bb);
    }
  }

  Traffic Run() {
    MakeEgo();
    MakeInitialVehicles();
    MakeParked();
    MakePedestrians();
    ScheduleSpawns();
    for (int step = 0; step < n_steps_; ++step) Step(step);
    Traffic out;
    out.dt_s = kDt;
    out.duration_s = opt_.duration_s;
    out.ego = agents_[0].track;
    for (size_t i = 1; i < agents_.size(); ++i)
      if (!agents_[i].track.poses.empty()) out.agents.push_back(agents_[i].track);
    for (size_t i = 0; i < out.agents.size(); ++i) out.agents[i].id = static_cast<int>(i) + 1;
    return out;
  }

 private:
  /// Walks the lane graph from `lane`; appends centrelines, stops and lane changes.
  void BuildVehiclePath(Agent& a, int lane, double start_offset, bool prefer_straight,
                        double lane_change_p) {
    Path& path = a.path;
    int cur = lane;
    int guard = 0;
    while (cur >= 0 && guard++ < 64) {
      const Lane& l = w_.lanes[cur];
      std::vector<Vec2> pts = l.center;
      int next_lane = cur;
      // Lane change across this piece to a same-direction neighbour.
      const double len = PolylineLength(l.center);
      if (!l.connector && len > 40.0 && rng_.Chance(lane_change_p)) {
        const int nb = rng_.Chance(0.5) ? l.left_neighbor : l.right_neighbor;
        const int alt = nb >= 0 ? nb : (l.left_neighbor >= 0 ? l.left_neighbor : l.right_neighbor);
        if (alt >= 0 && w_.lanes[alt].center.size() == pts.size()) {
          const auto& q = w_.lanes[alt].center;
          const double f0 = rng_.Uniform(0.1, 0.4), span = std::min(0.5, 30.0 / len);
          for (size_t i = 0; i < pts.size(); ++i) {
            const double f = double(i) / double(pts.size() - 1);
            double u = std::clamp((f - f0) / span, 0.0, 1.0);
            u = u * u * (3.0 - 2.0 * u);
            pts[i] = (1.0 - u) * pts[i] + u * q[i];
          }
          next_lane = alt;
        }
      }
      const double base = path.pts.empty() ? 0.0 : path.Length();
      if (path.pts.empty() && start_offset > 0.0) {
        // Start part-way along the first lane.
        std::vector<Vec2> cut;
        double acc = 0.0;
        for (size_t i = 0; i < pts.size(); ++i) {
          if (i > 0) acc += (pts[i] - pts[i - 1]).norm();
          if (acc >= start_offset) cut.push_back(pts[i]);
        }
        pts = cut.size() >= 2 ? cut : std::vector<Vec2>{pts[pts.size() - 2], pts.back()};
      }
      for (const auto& p : pts) path.pts.push_back(p);
      path.Finish();
      const Lane& ln = w_.lanes[next_lane];
      if (ln.junction_ahead >= 0) {
        Stop st;
        st.junction = ln.junction_ahead;
        st.s = path.Length() - std::max(0.0, ln.stop_offset_m) - 0.5;
        st.priority = ln.main_road_priority;
        st.wait_s = rng_.Uniform(0.8, 2.5);
        (void)base;
        a.stops.push_back(st);
      }
      const auto& outs = ln.outgoing;
      if (outs.empty()) break;
      if (prefer_straight) {
        int best = outs[0];
        double best_turn = 1e9;
        for (int o : outs) {
          const Lane& c = w_.lanes[o];
          const double turn = std::abs(WrapAngle(c.arcs.back().end.yaw - c.arcs.front().start.yaw));
          if (turn < best_turn - 1e-9) best_turn = turn, best = o;
        }
        cur = best;
      } else {
        cur = outs[rng_.Int(static_cast<int>(outs.size()))];
      }
    }
  }

  void MakeEgo() {
    Agent ego;
    ego.track.id = 0;
    ego.track.category = "vehicle.car";
    ego.track.length_m = 4.08;
    ego.track.width_m = 1.73;
    ego.track.height_m = 1.56;
    BuildVehiclePath(ego, w_.ego_lane, 0.0, true, 0.35);
    ego.s = opt_.ego_start_s;
    ego.v_base = rng_.Uniform(8.0, 11.5);
    ego.v0 = ego.v_base;
    ego.v = ego.v_base * 0.8;
    ego.alive = true;
    agents_.push_back(std::move(ego));
  }

  bool FarFromVehicles(const Vec2& p, double min_dist) const {
    for (const auto& o : agents_) {
      if (!o.vehicle || !o.alive) continue;
      if ((Vec2(o.pose.x, o.pose.y) - p).norm() < min_dist) return false;
      if (o.path.pts.empty()) continue;
      const Vec2 q = o.path.Point(o.s);
      if ((q - p).norm() < min_dist) return false;
    }
    return true;
  }

  void MakeInitialVehicles() {
    std::vector<int> lanes;
    for (size_t i = 0; i < w_.lanes.size(); ++i)
      if (!w_.lanes[i].connector) lanes.push_back(static_cast<int>(i));
    const int n = static_cast<int>(std::lround((5 + lanes.size() / 4.0) * opt_.density));
    for (int k = 0, tries = 0; k < n && tries < 10 * n; ++tries) {
      const int lane = lanes[rng_.Int(static_cast<int>(lanes.size()))];
      const double len = PolylineLength(w_.lanes[lane].center);
      const double off = rng_.Uniform(0.0, std::max(0.0, len - 2.0));
      const Vec2 p = PolylinePose(w_.lanes[lane].center, off).ToParent(Vec2::Zero());
      if (!FarFromVehicles(p, 14.0)) continue;
      Agent a;
      SetVehicleBody(a, rng_, true, opt_.truck_share, opt_.bus_share);
      BuildVehiclePath(a, lane, off, rng_.Chance(0.5), 0.25);
      if (a.path.Length() < 5.0) continue;
      InitVehicle(a, 0);
      agents_.push_back(std::move(a));
      ++k;
    }
  }

  void InitVehicle(Agent& a, int step) {
    a.vehicle = true;
    a.alive = true;
    a.spawn_step = step;
    a.s = 0.0;
    a.v_base = rng_.Uniform(6.5, 12.5) * (a.track.kind == AgentKind::kCar ? 1.0 : 0.8);
    a.v0 = a.v_base;
    a.v = std::min(a.v_base, a.path.LimitAt(0.0)) * rng_.Uniform(0.5, 1.0);
    a.next_change_t = step * kDt + rng_.Uniform(3.0, 8.0);
    a.pose = a.path.PoseAt(0.0);
  }

  void MakeParked() {
    for (const auto& slot : w_.parking_slots) Park(slot, 5.5);
    // Car-park bays lie 2.7 m apart, side by side.
    for (const auto& slot : w_.carpark_slots) Park(slot, 2.2);
  }

  void Park(const std::array<Vec2, 2>& slot, double clearance_m) {
    {
      if (!rng_.Chance(opt_.parked_fill * std::min(1.0, opt_.density))) return;
      Agent a;
      SetVehicleBody(a, rng_, false, 0.0, 0.0);
      if (rng_.Chance(opt_.parked_van_share)) {  // vans parked at the curb
        a.track.length_m = rng_.Uniform(5.0, 5.6);
        a.track.height_m = rng_.Uniform(1.9, 2.3);
        a.track.width_m = 2.0;
      }
      a.track.parked = true;
      a.vehicle = false;  // static: not simulated, but an obstacle
      a.alive = true;
      const double jitter = rng_.Uniform(-0.15, 0.15);
      const Vec2 d = slot[1];
      const Vec2 p = slot[0] + Vec2(-d.y(), d.x()) * jitter;
      a.pose = {p.x(), p.y(), WrapAngle(std::atan2(d.y(), d.x()) + rng_.Uniform(-0.04, 0.04))};
      if (!FarFromVehicles(p, clearance_m)) return;
      agents_.push_back(std::move(a));
    }
  }

  Vec2 MainPoint(double s, double lateral) const {
    const Pose2 q = PolylinePose(w_.main_reference, s);
    return Vec2(q.x, q.y) + lateral * Vec2(-std::sin(q.yaw), std::cos(q.yaw));
  }

  void MakePedestrians() {
    std::vector<double> sides;
    if (w_.walk_offset_left != 0.0) sides.push_back(w_.walk_offset_left);
    if (w_.walk_offset_right != 0.0) sides.push_back(w_.walk_offset_right);
    if (sides.empty()) return;
    const double ref_len = PolylineLength(w_.main_reference);
    const int n = static_cast<int>(std::lround(rng_.Range(10, 18) * opt_.density));
    for (int k = 0; k < n; ++k) {
      Agent a;
      a.vehicle = false;
      a.alive = true;
      a.track.kind = AgentKind::kPedestrian;
      a.track.category = "human.pedestrian.adult";
      a.track.length_m = rng_.Uniform(0.6, 0.8);
      a.track.width_m = rng_.Uniform(0.55, 0.7);
      a.track.height_m = rng_.Uniform(1.6, 1.9);
      static const std::array<std::array<unsigned char, 3>, 6> kClothes = {{{{60, 40, 160}},
                                                                            {{170, 110, 40}},
                                                                            {{40, 40, 40}},
                                                                            {{60, 150, 200}},
                                                                            {{200, 200, 200}},
                                                                            {{40, 110, 60}}}};
      a.track.bgr = kClothes[rng_.Int(6)];
      const int si = rng_.Int(static_cast<int>(sides.size()));
      double lat = sides[si];
      const int dir = rng_.Chance(0.5) ? 1 : -1;
      const double speed = rng_.Uniform(1.0, 1.6);
      const double walk = speed * opt_.duration_s + 4.0;
      double s0 =
          rng_.Uniform(std::max(2.0, opt_.ego_start_s - 25.0),
                       std::min(ref_len - 2.0, opt_.ego_start_s + 20.0 + 10.0 * opt_.duration_s));
      // Some walkers head for a crossing, wait at the kerb and cross.
      double cross_s = -1.0;
      if (sides.size() == 2 && !w_.crossing_s.empty() && rng_.Chance(0.55)) {
        cross_s = w_.crossing_s[rng_.Int(static_cast<int>(w_.crossing_s.size()))];
        s0 = cross_s - dir * rng_.Uniform(2.0, 14.0);
      }
      auto along = [&](double sa, double sb, double l) {
        const int m = std::max(1, static_cast<int>(std::ceil(std::abs(sb - sa) / 0.5)));
        for (int i = 0; i <= m; ++i) {
          const double s = std::clamp(sa + (sb - sa) * i / m, 0.0, ref_len);
          a.path.pts.push_back(MainPoint(s, l));
        }
      };
      if (cross_s >= 0.0) {
        along(s0, cross_s, lat);
        a.path.Finish();
        const double kerb = a.path.Length() + 1.2;
        const double other = lat == sides[0] ? sides[1] : sides[0];
        const int m = static_cast<int>(std::ceil(std::abs(other - lat) / 0.5));
        for (int i = 1; i <= m; ++i)
          a.path.pts.push_back(MainPoint(cross_s, lat + (other - lat) * i / m));
        along(cross_s, cross_s + dir * std::max(5.0, walk - std::abs(cross_s - s0)), other);
        a.pauses.push_back({kerb, rng_.Uniform(0.5, 3.5)});
        lat = other;
      } else {
        along(s0, s0 + dir * walk, lat);
        if (rng_.Chance(0.4)) a.pauses.push_back({rng_.Uniform(1.0, 10.0), rng_.Uniform(1.5, 5.0)});
      }
      a.path.Finish();
      if (a.path.Length() < 1.0) continue;
      a.v_base = rng_.Chance(0.12) ? 0.0 : speed;  // a few stand and wait (on the sidewalk)
      if (a.v_base == 0.0 && OnRoad(a.path.Point(0.0))) a.v_base = speed;
      a.v = a.v_base;
      a.pose = a.path.PoseAt(0.0);
      if (!FarFromPedestrians(Vec2(a.pose.x, a.pose.y))) continue;
      agents_.push_back(std::move(a));
    }
  }

  bool FarFromPedestrians(const Vec2& p) const {
    for (const auto& o : agents_)
      if (o.track.kind == AgentKind::kPedestrian && (Vec2(o.pose.x, o.pose.y) - p).norm() < 1.2)
        return false;
    return true;
  }

  void ScheduleSpawns() {
    for (size_t i = 0; i < w_.lanes.size(); ++i) {
      const Lane& l = w_.lanes[i];
      if (l.connector || !l.incoming.empty()) continue;
      double t = rng_.Uniform(1.0, 7.0);
      while (t < opt_.duration_s - 2.0) {
        spawns_.push_back({static_cast<int>(std::llround(t / kDt)), static_cast<int>(i)});
        t += rng_.Uniform(8.0, 16.0) / std::max(0.1, opt_.density);
      }
    }
    std::stable_sort(spawns_.begin(), spawns_.end());
  }

  bool JunctionOccupied(int j, const Agent* self) const {
    const Junction& jn = w_.junctions[j];
    for (const auto& o : agents_) {
      if (&o == self || !o.alive || !o.vehicle) continue;
      if ((Vec2(o.pose.x, o.pose.y) - jn.center).norm() > jn.radius_m + 2.0) continue;
      if (PointInPolygon(jn.polygon, Vec2(o.pose.x, o.pose.y))) return true;
    }
    return false;
  }

  bool OnRoad(const Vec2& p) const {
    for (size_t k = 0; k < w_.segments.size(); ++k) {
      const auto& bb = seg_boxes_[k];
      if (p.x() < bb[0] || p.x() > bb[2] || p.y() < bb[1] || p.y() > bb[3]) continue;
      if (PointInPolygon(w_.segments[k].polygon, p)) return true;
    }
    return false;
  }

  /// No other vehicle has been ready to enter junction j for longer.
  bool FirstInLine(int j, double ready_since, size_t self) const {
    for (size_t k = 0; k < agents_.size(); ++k) {
      const Agent& o = agents_[k];
      if (k == self || !o.alive || !o.vehicle) continue;
      for (const auto& st : o.stops) {
        if (st.junction != j || st.done || st.priority || st.ready_since < 0.0) continue;
        if (st.ready_since < ready_since || (st.ready_since == ready_since && k < self))
          return false;
      }
    }
    return true;
  }

  bool CrossingVehicleInJunction(int j, const Agent& self) const {
    const Junction& jn = w_.junctions[j];
    for (const auto& o : agents_) {
      if (&o == &self || !o.alive || !o.vehicle) continue;
      if (std::abs(WrapAngle(o.pose.yaw - self.pose.yaw)) < 0.5) continue;
      if ((Vec2(o.pose.x, o.pose.y) - jn.center).norm() > jn.radius_m + 2.0) continue;
      if (PointInPolygon(jn.polygon, Vec2(o.pose.x, o.pose.y))) return true;
    }
    return false;
  }

  bool PriorityTrafficNear(int j, const Agent* self) const {
    for (const auto& o : agents_) {
      if (&o == self || !o.alive || !o.vehicle || o.v < 1.0) continue;
      for (const auto& st : o.stops)
        if (st.junction == j && st.priority && !st.done && st.s - o.s > -1.0 && st.s - o.s < 35.0)
          return true;
    }
    return false;
  }

  void Step(int step) {
    const double t = step * kDt;
    // Spawns at road entries.
    while (next_spawn_ < spawns_.size() && spawns_[next_spawn_].first <= step) {
      const int lane = spawns_[next_spawn_++].second;
      const Vec2 p = w_.lanes[lane].center.front();
      if (!FarFromVehicles(p, 16.0)) continue;
      Agent a;
      SetVehicleBody(a, rng_, true, opt_.truck_share, opt_.bus_share);
      BuildVehiclePath(a, lane, 0.0, rng_.Chance(0.4), 0.25);
      if (a.path.Length() < 5.0) continue;
      InitVehicle(a, step);
      agents_.push_back(std::move(a));
    }
    // Snapshot of everyone's state at the start of the step.
    struct Snap {
      Vec2 p;
      double yaw, v, l, w;
      bool alive, ped;
      int id;
    };
    // Pedestrians matter to drivers once they are on the carriageway.
    std::vector<Snap> snap(agents_.size());
    for (size_t i = 0; i < agents_.size(); ++i) {
      const Agent& a = agents_[i];
      snap[i] = {Vec2(a.pose.x, a.pose.y),
                 a.pose.yaw,
                 a.v,
                 a.track.length_m,
                 a.track.width_m,
                 a.alive,
                 a.track.kind == AgentKind::kPedestrian,
                 static_cast<int>(i)};
      if (snap[i].ped && snap[i].alive && !OnRoad(snap[i].p)) snap[i].alive = false;
    }
    std::vector<bool> junction_released(w_.junctions.size(), false);
    for (size_t i = 0; i < agents_.size(); ++i) {
      Agent& a = agents_[i];
      if (!a.alive) continue;
      if (a.track.parked) {
        Record(a, step);
        continue;
      }
      if (a.track.kind == AgentKind::kPedestrian) {
        StepPedestrian(a);
        if (a.alive) Record(a, step);
        continue;
      }
      // Desired speed changes now and then (accelerate / slow down).
      if (t >= a.next_change_t) {
        a.v0 = a.v_base * rng_.Uniform(0.55, 1.2);
        a.next_change_t = t + rng_.Uniform(4.0, 9.0);
      }
      double v_des = a.v0;
      for (double ahead = 0.0; ahead <= 40.0; ahead += 2.0) {
        const double lim = a.path.LimitAt(a.s + ahead);
        v_des = std::min(v_des, std::sqrt(lim * lim + 2.0 * 1.5 * ahead));
      }
      // Nearest obstacle on the path.
      double gap = 1e9, v_lead = 0.0;
      const Pose2 me = a.pose;
      const Vec2 dir(std::cos(me.yaw), std::sin(me.yaw));
      for (size_t j = 0; j < snap.size(); ++j) {
        if (j == i || !snap[j].alive) continue;
        const Vec2 d = snap[j].p - Vec2(me.x, me.y);
        if (d.squaredNorm() > 70.0 * 70.0) continue;
        const double dx = d.dot(dir);
        if (dx < -1.0) continue;
        const double dh = std::abs(WrapAngle(snap[j].yaw - me.yaw));
        // Crossing and oncoming vehicles are left to the junction rules below
        // (waiting on them here could deadlock two vehicles in a box).
        if (!snap[j].ped && dh > 1.3) continue;
        double best = 1e9, s_at = 0.0;
        for (double u = std::max(0.0, dx - 6.0); u <= dx + 6.0; u += 1.0) {
          const double dist = (a.path.Point(a.s + u) - snap[j].p).norm();
          if (dist < best) best = dist, s_at = u;
        }
        const double lat_lim = 0.5 * a.track.width_m + 0.5 * snap[j].w + (snap[j].ped ? 0.8 : 0.3);
        if (best > lat_lim) continue;
        const double ext =
            0.5 * (snap[j].l * std::abs(std::cos(dh)) + snap[j].w * std::abs(std::sin(dh)));
        const double g = s_at - 0.5 * a.track.length_m - ext;
        if (g < gap) {
          gap = g;
          v_lead = snap[j].ped ? 0.0 : snap[j].v * std::cos(dh);
        }
      }
      // Stop lines.
      for (auto& st : a.stops) {
        if (st.done) continue;
        const double g = st.s - (a.s + 0.5 * a.track.length_m);
        if (st.priority) {
          // Main road: no stop, but do not enter while a crossing vehicle is in the box.
          if (g < -1.0) {
            st.done = true;
            continue;
          }
          if (g < 25.0 && CrossingVehicleInJunction(st.junction, a) && g < gap)
            gap = std::max(0.05, g), v_lead = 0.0;
          break;
        }
        if (g < -3.0) {
          st.done = true;
          continue;
        }
        if (g < 2.0 && a.v < 0.5) st.waited_s += kDt;
        if (st.waited_s >= st.wait_s && st.ready_since < 0.0) st.ready_since = t;
        const bool may_go =
            st.ready_since >= 0.0 && !junction_released[st.junction] &&
            FirstInLine(st.junction, st.ready_since, i) && !JunctionOccupied(st.junction, &a) &&
            (w_.junctions[st.junction].all_way_stop || !PriorityTrafficNear(st.junction, &a));
        if (may_go) {
          st.done = true;
          junction_released[st.junction] = true;
          continue;
        }
        if (g < gap) gap = std::max(0.05, g), v_lead = 0.0;
        break;  // only the next stop line matters
      }
      // Intelligent Driver Model.
      const double a_max = 1.6, b = 2.2, s0 = 2.0, T = 1.2;
      double acc;
      const double free = 1.0 - std::pow(std::max(0.0, a.v) / std::max(0.5, v_des), 4);
      if (gap < 1e8) {
        const double s_star =
            s0 + std::max(0.0, a.v * T + a.v * (a.v - v_lead) / (2 * std::sqrt(a_max * b)));
        const double g = std::max(0.1, gap);
        acc = a_max * (free - (s_star / g) * (s_star / g));
      } else {
        acc = a_max * free;
      }
      acc = std::clamp(acc, -7.0, a_max);
      a.v = std::max(0.0, a.v + acc * kDt);
      a.s += a.v * kDt;
      if (a.s >= a.path.Length() - 0.3) {
        if (i == 0) {  // the ego waits at the end of its road
          a.s = a.path.Length() - 0.3;
          a.v = 0.0;
        } else {
          a.alive = false;
          continue;
        }
      }
      a.pose = a.path.PoseAt(a.s);
      Record(a, step);
    }
  }

  void StepPedestrian(Agent& a) {
    if (a.pause_left > 0.0) {
      a.pause_left -= kDt;
      a.v = 0.0;
    } else if (a.next_pause < a.pauses.size() && a.s >= a.pauses[a.next_pause].first) {
      // Pauses happen at the kerb or on the sidewalk, never on the road.
      const double len = a.pauses[a.next_pause++].second;
      if (!OnRoad(Vec2(a.pose.x, a.pose.y))) a.pause_left = len;
      a.v = 0.0;
    } else {
      a.v = a.v_base;
      a.s = std::min(a.path.Length(), a.s + a.v * kDt);
      if (a.s >= a.path.Length()) {
        a.alive = false;  // walked out of the scene
        return;
      }
    }
    const Pose2 p = a.path.PoseAt(a.s);
    a.pose = {p.x, p.y, a.v > 0.0 || a.track.poses.empty() ? p.yaw : a.pose.yaw};
  }

  void Record(Agent& a, int step) {
    if (a.track.poses.empty()) a.track.first_step = step;
    a.track.poses.push_back(a.pose);
    a.track.speed_mps.push_back(a.v);
  }

  const World& w_;
  Rng& rng_;
  TrafficOptions opt_;
  int n_steps_ = 0;
  std::vector<Agent> agents_;
  std::vector<std::pair<int, int>> spawns_;  // (step, lane)
  size_t next_spawn_ = 0;
  std::vector<std::array<double, 4>> seg_boxes_;  // x0, y0, x1, y1 of each road segment
};

}  // namespace

bool AgentTrack::ExistsAt(double t, double dt) const {
  const double k = t / dt - first_step;
  return k >= -1e-6 && k <= static_cast<double>(poses.size()) - 1.0 + 1e-6;
}

Pose2 AgentTrack::PoseAt(double t, double dt) const {
  if (poses.empty()) return {};
  double k = t / dt - first_step;
  k = std::clamp(k, 0.0, static_cast<double>(poses.size() - 1));
  const size_t i = std::min(static_cast<size_t>(k), poses.size() - 1);
  if (i + 1 >= poses.size()) return poses.back();
  const double f = k - static_cast<double>(i);
  const Pose2& a = poses[i];
  const Pose2& b = poses[i + 1];
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
          WrapAngle(a.yaw + f * WrapAngle(b.yaw - a.yaw))};
}

double AgentTrack::SpeedAt(double t, double dt) const {
  if (speed_mps.empty()) return 0.0;
  double k = std::clamp(t / dt - first_step, 0.0, static_cast<double>(speed_mps.size() - 1));
  const size_t i = std::min(static_cast<size_t>(k), speed_mps.size() - 1);
  if (i + 1 >= speed_mps.size()) return speed_mps.back();
  const double f = k - static_cast<double>(i);
  return speed_mps[i] + f * (speed_mps[i + 1] - speed_mps[i]);
}

Eigen::Vector2d AgentTrack::VelocityAt(double t, double dt) const {
  if (parked || poses.size() < 2) return Eigen::Vector2d::Zero();
  const double t0 = std::max(t - dt, first_step * dt);
  const double t1 = std::min(t + dt, (first_step + static_cast<double>(poses.size()) - 1) * dt);
  if (t1 - t0 < 1e-9) return Eigen::Vector2d::Zero();
  const Pose2 a = PoseAt(t0, dt), b = PoseAt(t1, dt);
  return Eigen::Vector2d(b.x - a.x, b.y - a.y) / (t1 - t0);
}

Traffic SimulateTraffic(const World& world, Rng& rng, const TrafficOptions& options) {
  return Simulator(world, rng, options).Run();
}

}  // namespace mapunc::synth
