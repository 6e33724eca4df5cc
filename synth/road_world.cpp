// Procedural road network of one scene (see road_world.hpp).
//
// The main road is a chain of pieces along a reference line (straight, arc,
// junction). Traffic drives on the right: lanes of the reference direction lie
// right of the reference line. A junction piece is a box; cross roads ("arms")
// leave it perpendicular to the left and/or right. Lane connectors join the
// lanes that meet at a junction.
#include "synth/road_world.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace mapunc::synth {
namespace {

constexpr double kSampleStep = 0.5;  // reference sampling (m)
constexpr double kKerbWidth = 0.25;  // kerb-stone band
constexpr double kArmWalk = 3.0;     // sidewalk width along arms
constexpr double kArmLength = 80.0;
constexpr double kCrossingDepth = 3.0;

enum class PieceKind { kStraight, kArc, kJunction };

struct CrossSection {
  int n_fwd = 1, n_bwd = 1;
  double lane_w = 3.5;
  double median = 0.15;  // half width of the double centre line zone
  double shoulder_r = 0.0, shoulder_l = 0.0;
  double walk_r = 0.0, walk_l = 0.0;  // 0: grass verge instead of sidewalk
  double CurbRight() const { return -(median + n_fwd * lane_w + shoulder_r); }
  double CurbLeft() const { return median + n_bwd * lane_w + shoulder_l; }
  double FwdOffset(int k) const { return -(median + (k + 0.5) * lane_w); }
  double BwdOffset(int k) const { return median + (k + 0.5) * lane_w; }
};

struct Piece {
  PieceKind kind = PieceKind::kStraight;
  std::vector<Vec2> p;
  std::vector<double> h;
  double length = 0.0;
  double radius = 0.0;
  int turn = 0;  // +1 left, -1 right (arcs)
  bool arm_left = false, arm_right = false;
  bool all_way_stop = false;
  std::vector<int> fwd_lanes, bwd_lanes;  // lane indices in World::lanes
};

struct Road {
  CrossSection cs;
  std::vector<Piece> pieces;
};

Vec2 Normal(double h) { return Vec2(-std::sin(h), std::cos(h)); }
Vec2 Dir(double h) { return Vec2(std::cos(h), std::sin(h)); }

Piece MakeStraight(const Vec2& p0, double h0, double len, PieceKind kind = PieceKind::kStraight) {
  Piece pc;
  pc.kind = kind;
  pc.length = len;
  const int n = std::max(1, static_cast<int>(std::ceil(len / kSampleStep)));
  for (int i = 0; i <= n; ++i) {
    pc.p.push_back(p0 + Dir(h0) * (len * i / n));
    pc.h.push_back(h0);
  }
  return pc;
}

Piece MakeArc(const Vec2& p0, double h0, double radius, double angle, int turn) {
  Piece pc;
  pc.kind = PieceKind::kArc;
  pc.radius = radius;
  pc.turn = turn;
  pc.length = radius * angle;
  const int n = std::max(2, static_cast<int>(std::ceil(pc.length / kSampleStep)));
  const Vec2 c = p0 + turn * radius * Normal(h0);
  for (int i = 0; i <= n; ++i) {
    const double h = h0 + turn * angle * i / n;
    pc.p.push_back(c + turn * radius * Vec2(std::sin(h), -std::cos(h)));
    pc.h.push_back(WrapAngle(h));
  }
  return pc;
}

std::vector<Vec2> Offset(const Piece& pc, double o) {
  std::vector<Vec2> out;
  out.reserve(pc.p.size());
  for (size_t i = 0; i < pc.p.size(); ++i) out.push_back(pc.p[i] + o * Normal(pc.h[i]));
  return out;
}

std::vector<Vec2> Band(const Piece& pc, double o1, double o2) {
  std::vector<Vec2> a = Offset(pc, o1), b = Offset(pc, o2);
  std::reverse(b.begin(), b.end());
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

template <typename T>
std::vector<T> Reversed(std::vector<T> v) {
  std::reverse(v.begin(), v.end());
  return v;
}

class Builder {
 public:
  Builder(Rng& rng, const WorldOptions& opt) : rng_(rng), opt_(opt) {}

  World Build() {
    BuildMainRoad();
    for (size_t r = 0; r < roads_.size(); ++r) EmitRoad(static_cast<int>(r));
    LinkPieces();
    for (const auto& j : junction_specs_) EmitJunction(j);
    PlaceBuildingsAndLights();
    ComputeExtent();
    for (const Piece& pc : roads_[0].pieces)
      for (size_t i = world_.main_reference.empty() ? 0 : 1; i < pc.p.size(); ++i)
        world_.main_reference.push_back(pc.p[i]);
    const CrossSection& m = roads_[0].cs;
    if (m.walk_l > 0) world_.walk_offset_left = m.CurbLeft() + kKerbWidth + m.walk_l / 2;
    if (m.walk_r > 0) world_.walk_offset_right = m.CurbRight() - kKerbWidth - m.walk_r / 2;
    world_.ego_lane = roads_[0].pieces[0].fwd_lanes[rng_.Int(roads_[0].cs.n_fwd)];
    return std::move(world_);
  }

 private:
  struct JunctionSpec {
    int piece;
    int arm_left = -1, arm_right = -1;  // road indices
  };

  CrossSection RandomSection(bool main) {
    CrossSection cs;
    const double u = rng_.Uniform();
    cs.n_fwd = main ? (u < 0.35 ? 1 : (u < 0.8 ? 2 : 3)) : (u < 0.7 ? 1 : 2);
    cs.n_bwd = main ? std::max(1, cs.n_fwd - rng_.Int(2)) : cs.n_fwd;
    cs.lane_w = rng_.Uniform(3.2, 3.7);
    const double floor = opt_.parking_shoulder_chance;
    cs.shoulder_r = rng_.Chance(std::max(floor, main ? 0.7 : 0.4)) ? 2.4 : 0.3;
    cs.shoulder_l = rng_.Chance(std::max(floor, main ? 0.6 : 0.4)) ? 2.4 : 0.3;
    cs.walk_r = rng_.Chance(0.75) ? rng_.Uniform(2.5, 3.0) : 0.0;
    cs.walk_l = rng_.Chance(0.75) ? rng_.Uniform(2.5, 3.0) : 0.0;
    return cs;
  }

  void BuildMainRoad() {
    Road main;
    main.cs = RandomSection(true);
    const double total = 60.0 + opt_.route_length_m + 90.0;
    double h = rng_.Uniform(-kPi, kPi);
    Vec2 p = opt_.origin;
    double s = 0.0;
    double next_junction = rng_.Uniform(85.0, 120.0);
    int n_junctions = 0;
    main.pieces.push_back(MakeStraight(p, h, 50.0));
    s = 50.0;
    while (s < total) {
      const Piece& last = main.pieces.back();
      p = last.p.back();
      h = last.h.back();
      if (s + 10.0 >= next_junction && last.kind != PieceKind::kJunction) {
        // Junction: a short straight approach, the box, and an exit straight.
        CrossSection arm = RandomSection(false);
        const double wc = std::max(-arm.CurbRight(), arm.CurbLeft());
        const double lb = wc + kKerbWidth + kArmWalk;
        Piece box = MakeStraight(p, h, 2.0 * lb, PieceKind::kJunction);
        const double u = rng_.Uniform();
        box.arm_left = u < 0.75;
        box.arm_right = u > 0.4;
        box.all_way_stop = rng_.Chance(0.35);
        JunctionSpec spec;
        spec.piece = static_cast<int>(main.pieces.size());
        pending_arm_sections_.push_back({arm, wc});
        main.pieces.push_back(box);
        junction_specs_.push_back(spec);
        s += 2.0 * lb;
        ++n_junctions;
        next_junction = s + rng_.Uniform(110.0, 170.0);
        const Piece& b = main.pieces.back();
        main.pieces.push_back(MakeStraight(b.p.back(), b.h.back(), 20.0));
        s += 20.0;
        continue;
      }
      const bool curve =
          last.kind != PieceKind::kArc && rng_.Chance(0.55) && next_junction - s > 60.0;
      if (curve) {
        const double radius = rng_.Uniform(45.0, 130.0);
        const double angle = std::min(rng_.Uniform(0.25, 0.8), (next_junction - s - 20.0) / radius);
        const int turn = rng_.Chance(0.5) ? 1 : -1;
        main.pieces.push_back(MakeArc(p, h, radius, angle, turn));
        s += radius * angle;
      } else {
        const double len =
            std::min(rng_.Uniform(25.0, 60.0), std::max(15.0, next_junction - s - 5.0));
        main.pieces.push_back(MakeStraight(p, h, len));
        s += len;
      }
    }
    roads_.push_back(main);
    // Arms of each junction.
    for (size_t j = 0; j < junction_specs_.size(); ++j) {
      JunctionSpec& spec = junction_specs_[j];
      // Copies: roads_ grows below, which would invalidate references into it.
      const Piece box = roads_[0].pieces[spec.piece];
      const CrossSection mcs = roads_[0].cs;
      const Vec2 c = 0.5 * (box.p.front() + box.p.back());
      const double hb = box.h.front();
      for (int side : {+1, -1}) {
        if ((side > 0 && !box.arm_left) || (side < 0 && !box.arm_right)) continue;
        Road arm;
        arm.cs = pending_arm_sections_[j].first;
        const double curb = side > 0 ? mcs.CurbLeft() : -mcs.CurbRight();
        const double ha = WrapAngle(hb + side * kPi / 2);
        arm.pieces.push_back(MakeStraight(c + side * curb * Normal(hb), ha, kArmLength));
        roads_.push_back(arm);
        (side > 0 ? spec.arm_left : spec.arm_right) = static_cast<int>(roads_.size()) - 1;
      }
    }
    std::string d;
    int arcs = 0;
    for (const auto& pc : roads_[0].pieces) arcs += pc.kind == PieceKind::kArc;
    d = arcs ? "curved road" : "straight road";
    int four = 0, tee = 0;
    for (const auto& pc : roads_[0].pieces)
      if (pc.kind == PieceKind::kJunction) (pc.arm_left && pc.arm_right ? four : tee)++;
    if (four) d += four > 1 ? ", 4-way intersections" : ", 4-way intersection";
    if (tee) d += tee > 1 ? ", T-intersections" : ", T-intersection";
    const CrossSection& m = roads_[0].cs;
    d += ", " + std::to_string(m.n_fwd + m.n_bwd) + " lanes";
    if (m.shoulder_l > 1.0 || m.shoulder_r > 1.0) d += ", parked cars";
    d += ", pedestrians";
    world_.description = d;
  }

  int AddSegment(std::vector<Vec2> poly, bool intersection) {
    world_.segments.push_back({std::move(poly), intersection});
    return static_cast<int>(world_.segments.size()) - 1;
  }

  void AddLane(Road& road, int r, int pi, int dir, int k) {
    Piece& pc = road.pieces[pi];
    const CrossSection& cs = road.cs;
    Lane lane;
    lane.road = r;
    lane.piece = pi;
    lane.direction = dir;
    lane.index = k;
    lane.width_m = cs.lane_w;
    const double o = dir > 0 ? cs.FwdOffset(k) : cs.BwdOffset(k);
    const double w2 = cs.lane_w / 2;
    const int n_dir = dir > 0 ? cs.n_fwd : cs.n_bwd;
    const bool opposite = (dir > 0 ? cs.n_bwd : cs.n_fwd) > 0;
    if (dir > 0) {
      lane.center = Offset(pc, o);
      lane.left = Offset(pc, o + w2);
      lane.right = Offset(pc, o - w2);
    } else {
      lane.center = Reversed(Offset(pc, o));
      lane.left = Reversed(Offset(pc, o - w2));
      lane.right = Reversed(Offset(pc, o + w2));
    }
    lane.left_type = k == 0 ? (opposite ? "DOUBLE_SOLID_YELLOW" : "NIL") : "SINGLE_DASHED_WHITE";
    lane.right_type = k == n_dir - 1 ? "NIL" : "SINGLE_DASHED_WHITE";
    ArcPiece a;
    const Vec2 p0 = lane.center.front(), p1 = lane.center.back();
    const double h0 = dir > 0 ? pc.h.front() : WrapAngle(pc.h.back() + kPi);
    const double h1 = dir > 0 ? pc.h.back() : WrapAngle(pc.h.front() + kPi);
    a.start = {p0.x(), p0.y(), h0};
    a.end = {p1.x(), p1.y(), h1};
    if (pc.kind == PieceKind::kArc) {
      a.radius_m = pc.radius - pc.turn * o;
      const int turn = pc.turn * dir;
      a.kind = turn > 0 ? 'L' : 'R';
      a.length_m = a.radius_m * pc.length / pc.radius;
    } else {
      a.kind = 'S';
      a.length_m = pc.length;
    }
    lane.arcs.push_back(a);
    lane.name = "lane/" + std::to_string(r) + "/" + std::to_string(pi) + "/" + std::to_string(dir) +
                "/" + std::to_string(k);
    world_.lanes.push_back(std::move(lane));
    (dir > 0 ? pc.fwd_lanes : pc.bwd_lanes).push_back(static_cast<int>(world_.lanes.size()) - 1);
  }

  void EmitRoad(int r) {
    Road& road = roads_[r];
    const CrossSection& cs = road.cs;
    const double cl = cs.CurbLeft(), cr = cs.CurbRight();
    for (size_t pi = 0; pi < road.pieces.size(); ++pi) {
      Piece& pc = road.pieces[pi];
      const bool junction = pc.kind == PieceKind::kJunction;
      const int seg = AddSegment(Band(pc, cl, cr), junction);
      // Kerb bands and what lies beyond them (the junction mouth is covered by the arm's asphalt).
      world_.kerbs.push_back(Band(pc, cl, cl + kKerbWidth));
      world_.kerbs.push_back(Band(pc, cr - kKerbWidth, cr));
      world_.road_edges.push_back({Offset(pc, cl), +1, cs.walk_l > 0.0, junction});
      world_.road_edges.push_back({Offset(pc, cr), -1, cs.walk_r > 0.0, junction});
      for (int side : {+1, -1}) {
        const double walk = side > 0 ? cs.walk_l : cs.walk_r;
        const bool arm_here = junction && (side > 0 ? pc.arm_left : pc.arm_right);
        if (walk <= 0.0 || arm_here) continue;
        const double c0 = side > 0 ? cl + kKerbWidth : cr - kKerbWidth;
        world_.walkways.push_back(Band(pc, c0, c0 + side * walk));
        world_.footpaths.push_back({Offset(pc, c0 + side * walk * 0.5)});
      }
      if (junction) continue;
      for (int k = 0; k < cs.n_fwd; ++k) AddLane(road, r, static_cast<int>(pi), +1, k);
      for (int k = 0; k < cs.n_bwd; ++k) AddLane(road, r, static_cast<int>(pi), -1, k);
      for (int k = 0; k < cs.n_fwd; ++k) {
        Lane& l = world_.lanes[pc.fwd_lanes[k]];
        l.segment = seg;
        if (k > 0) l.left_neighbor = pc.fwd_lanes[k - 1];
        if (k + 1 < cs.n_fwd) l.right_neighbor = pc.fwd_lanes[k + 1];
      }
      for (int k = 0; k < cs.n_bwd; ++k) {
        Lane& l = world_.lanes[pc.bwd_lanes[k]];
        l.segment = seg;
        if (k > 0) l.left_neighbor = pc.bwd_lanes[k - 1];
        if (k + 1 < cs.n_bwd) l.right_neighbor = pc.bwd_lanes[k + 1];
      }
      // Centre: double solid yellow, a road divider.
      world_.dividers.push_back({Offset(pc, 0.0), true, "DOUBLE_SOLID_YELLOW", seg});
      world_.markings.push_back({Offset(pc, 0.1), 0.1, Paint::kYellow, 0.0, 0.0});
      world_.markings.push_back({Offset(pc, -0.1), 0.1, Paint::kYellow, 0.0, 0.0});
      // Lane dividers between same-direction lanes: dashed white.
      for (int k = 1; k < cs.n_fwd; ++k) {
        const double o = -(cs.median + k * cs.lane_w);
        world_.dividers.push_back({Offset(pc, o), false, "SINGLE_DASHED_WHITE", seg});
        world_.markings.push_back({Offset(pc, o), 0.15, Paint::kWhite, 3.0, 6.0});
      }
      for (int k = 1; k < cs.n_bwd; ++k) {
        const double o = cs.median + k * cs.lane_w;
        world_.dividers.push_back({Reversed(Offset(pc, o)), false, "SINGLE_DASHED_WHITE", seg});
        world_.markings.push_back({Reversed(Offset(pc, o)), 0.15, Paint::kWhite, 3.0, 6.0});
      }
      // Curb-side parking slots (shoulder wide enough).
      for (int side : {+1, -1}) {
        const double sh = side > 0 ? cs.shoulder_l : cs.shoulder_r;
        if (sh < 2.0) continue;
        const double o = side > 0 ? cl - sh / 2 : cr + sh / 2;
        const std::vector<Vec2> line = Offset(pc, o);
        for (double s = 7.0; s + 4.0 < pc.length; s += 6.5) {
          const Pose2 q = PolylinePose(line, s);
          const double yaw = side > 0 ? WrapAngle(q.yaw + kPi) : q.yaw;
          world_.parking_slots.push_back({Vec2(q.x, q.y), Vec2(std::cos(yaw), std::sin(yaw))});
        }
      }
    }
  }

  int LaneOf(const Piece& pc, int dir, int k) const {
    const auto& v = dir > 0 ? pc.fwd_lanes : pc.bwd_lanes;
    if (v.empty()) return -1;
    return v[std::min<int>(k, static_cast<int>(v.size()) - 1)];
  }

  void Connect(int from, int to) {
    world_.lanes[from].outgoing.push_back(to);
    world_.lanes[to].incoming.push_back(from);
  }

  void LinkPieces() {
    for (const Road& road : roads_) {
      for (size_t pi = 0; pi + 1 < road.pieces.size(); ++pi) {
        const Piece& a = road.pieces[pi];
        const Piece& b = road.pieces[pi + 1];
        if (a.kind == PieceKind::kJunction || b.kind == PieceKind::kJunction) continue;
        for (int k = 0; k < road.cs.n_fwd; ++k) Connect(LaneOf(a, +1, k), LaneOf(b, +1, k));
        for (int k = 0; k < road.cs.n_bwd; ++k) Connect(LaneOf(b, -1, k), LaneOf(a, -1, k));
      }
    }
  }

  struct Approach {
    std::vector<int> in, out;  // lane indices, innermost first
  };

  /// A connector from the end of lane `a` to the start of lane `b`.
  int AddConnector(int a, int b, double width) {
    const Lane& la = world_.lanes[a];
    const Lane& lb = world_.lanes[b];
    const Vec2 pa = la.center.back(), pb = lb.center.front();
    const double ha = la.arcs.back().end.yaw, hb = lb.arcs.front().start.yaw;
    const Pose2 fa{pa.x(), pa.y(), ha};
    const Vec2 q = fa.FromParent(pb);
    const double turn = WrapAngle(hb - ha);
    Lane c;
    c.connector = true;
    c.width_m = width;
    auto straight = [&](const Vec2& p0, const Vec2& p1) {
      ArcPiece s;
      const Vec2 d = p1 - p0;
      const double yaw = std::atan2(d.y(), d.x());
      s.kind = 'S';
      s.start = {p0.x(), p0.y(), yaw};
      s.end = {p1.x(), p1.y(), yaw};
      s.length_m = d.norm();
      const int n = std::max(1, static_cast<int>(std::ceil(s.length_m / kSampleStep)));
      for (int i = (c.center.empty() ? 0 : 1); i <= n; ++i)
        c.center.push_back(p0 + d * (double(i) / n));
      c.arcs.push_back(s);
    };
    if (std::abs(turn) < 0.3) {
      straight(pa, pb);
    } else {
      const int sign = turn > 0 ? 1 : -1;
      const double dx = q.x(), dy = std::abs(q.y());
      const double r = std::max(2.0, std::min(dx, dy));
      const Vec2 p1 = dx - r > 0.05 ? fa.ToParent(Vec2(dx - r, 0.0)) : pa;
      if (dx - r > 0.05)
        straight(pa, p1);
      else
        c.center.push_back(pa);
      ArcPiece arc;
      arc.kind = sign > 0 ? 'L' : 'R';
      arc.radius_m = r;
      arc.length_m = r * kPi / 2;
      arc.start = {p1.x(), p1.y(), ha};
      const Vec2 cc = p1 + sign * r * Normal(ha);
      const int n = std::max(4, static_cast<int>(std::ceil(arc.length_m / kSampleStep)));
      for (int i = 1; i <= n; ++i) {
        const double h = ha + sign * (kPi / 2) * i / n;
        c.center.push_back(cc + sign * r * Vec2(std::sin(h), -std::cos(h)));
      }
      const Vec2 p2 = c.center.back();
      arc.end = {p2.x(), p2.y(), WrapAngle(ha + sign * kPi / 2)};
      c.arcs.push_back(arc);
      if ((pb - p2).norm() > 0.05) straight(p2, pb);
    }
    c.left = OffsetPolyline(c.center, width / 2);
    c.right = OffsetPolyline(c.center, -width / 2);
    c.name = "connector/" + la.name + "->" + lb.name;
    world_.lanes.push_back(std::move(c));
    const int ci = static_cast<int>(world_.lanes.size()) - 1;
    Connect(a, ci);
    Connect(ci, b);
    return ci;
  }

  void EmitJunction(const JunctionSpec& spec) {
    Road& main = roads_[0];
    const Piece& box = main.pieces[spec.piece];
    const Piece& before = main.pieces[spec.piece - 1];
    const Piece& after = main.pieces[spec.piece + 1];
    const CrossSection& mcs = main.cs;
    const Vec2 c = 0.5 * (box.p.front() + box.p.back());
    Junction jn;
    jn.center = c;
    jn.polygon = world_.segments[0].polygon;  // replaced below
    jn.all_way_stop = box.all_way_stop;
    std::vector<Approach> apps;
    Approach a0;  // from before the box
    for (int k = 0; k < mcs.n_fwd; ++k) a0.in.push_back(LaneOf(before, +1, k));
    for (int k = 0; k < mcs.n_bwd; ++k) a0.out.push_back(LaneOf(before, -1, k));
    Approach a1;  // from after the box
    for (int k = 0; k < mcs.n_bwd; ++k) a1.in.push_back(LaneOf(after, -1, k));
    for (int k = 0; k < mcs.n_fwd; ++k) a1.out.push_back(LaneOf(after, +1, k));
    apps.push_back(a0);
    apps.push_back(a1);
    double wc = 0.0;
    for (int arm_road : {spec.arm_left, spec.arm_right}) {
      if (arm_road < 0) continue;
      const Road& arm = roads_[arm_road];
      const Piece& ap = arm.pieces[0];
      Approach a;
      for (int k = 0; k < arm.cs.n_bwd; ++k) a.in.push_back(LaneOf(ap, -1, k));
      for (int k = 0; k < arm.cs.n_fwd; ++k) a.out.push_back(LaneOf(ap, +1, k));
      apps.push_back(a);
      wc = std::max(-arm.cs.CurbRight(), arm.cs.CurbLeft());
      // Arm crossing (on the arm, just outside the box) and its stop line.
      const int seg = world_.lanes[a.in[0]].segment;
      Crossing x;
      const Vec2 d = Dir(ap.h[0]), n = Normal(ap.h[0]);
      const Vec2 o = ap.p[0];
      const double s0 = kKerbWidth, s1 = kKerbWidth + kCrossingDepth;
      x.corners = {o + d * s0 + n * arm.cs.CurbRight(), o + d * s1 + n * arm.cs.CurbRight(),
                   o + d * s1 + n * arm.cs.CurbLeft(), o + d * s0 + n * arm.cs.CurbLeft()};
      x.segment = seg;
      world_.crossings.push_back(x);
      const double sl = s1 + 0.8;
      const double inner = arm.cs.median, outer = arm.cs.median + arm.cs.n_bwd * arm.cs.lane_w;
      StopLine st;
      st.corners = {o + d * (sl - 0.2) + n * inner, o + d * (sl + 0.2) + n * inner,
                    o + d * (sl + 0.2) + n * outer, o + d * (sl - 0.2) + n * outer};
      st.crossing = static_cast<int>(world_.crossings.size()) - 1;
      world_.stop_lines.push_back(st);
      for (int l : a.in) world_.lanes[l].stop_offset_m = sl;
      for (int l : a.in) world_.lanes[l].junction_ahead = static_cast<int>(world_.junctions.size());
    }
    // Main-road crossings lie in the box in front of the arm sidewalks; stop lines just outside.
    const double hb = box.h.front();
    const Vec2 d = Dir(hb), n = Normal(hb);
    const double lb = box.length / 2;
    const int box_seg = FindSegmentOfPiece(spec.piece);
    for (int side : {-1, +1}) {
      const bool crossing = rng_.Chance(0.85);
      const double x0 = side * (wc + kKerbWidth), x1 = side * lb;
      if (crossing) {
        double s_box = 0.0;
        for (int i = 0; i < spec.piece; ++i) s_box += main.pieces[i].length;
        world_.crossing_s.push_back(s_box + lb + 0.5 * (x0 + x1));
        Crossing x;
        x.corners = {c + d * x0 + n * mcs.CurbRight(), c + d * x1 + n * mcs.CurbRight(),
                     c + d * x1 + n * mcs.CurbLeft(), c + d * x0 + n * mcs.CurbLeft()};
        x.segment = box_seg;
        world_.crossings.push_back(x);
      }
      const double sl = side * (lb + 0.8);
      const double inner = side < 0 ? -mcs.median : mcs.median;
      const double outer =
          side < 0 ? -(mcs.median + mcs.n_fwd * mcs.lane_w) : mcs.median + mcs.n_bwd * mcs.lane_w;
      StopLine st;
      st.corners = {c + d * (sl - 0.2) + n * inner, c + d * (sl + 0.2) + n * inner,
                    c + d * (sl + 0.2) + n * outer, c + d * (sl - 0.2) + n * outer};
      st.crossing = crossing ? static_cast<int>(world_.crossings.size()) - 1 : -1;
      world_.stop_lines.push_back(st);
    }
    for (int l : apps[0].in) world_.lanes[l].stop_offset_m = 0.8;
    for (int l : apps[1].in) world_.lanes[l].stop_offset_m = 0.8;
    const int jidx = static_cast<int>(world_.junctions.size());
    for (int l : apps[0].in) world_.lanes[l].junction_ahead = jidx;
    for (int l : apps[1].in) world_.lanes[l].junction_ahead = jidx;
    for (int l : apps[0].in) world_.lanes[l].main_road_priority = !box.all_way_stop;
    for (int l : apps[1].in) world_.lanes[l].main_road_priority = !box.all_way_stop;
    // Connectors between every pair of approaches (no U-turns).
    for (size_t ai = 0; ai < apps.size(); ++ai) {
      for (size_t bi = 0; bi < apps.size(); ++bi) {
        if (ai == bi || apps[ai].in.empty() || apps[bi].out.empty()) continue;
        // Values, not references: AddConnector grows world_.lanes.
        const double width = world_.lanes[apps[ai].in[0]].width_m;
        const double turn = WrapAngle(world_.lanes[apps[bi].out[0]].arcs.front().start.yaw -
                                      world_.lanes[apps[ai].in[0]].arcs.back().end.yaw);
        const auto& in = apps[ai].in;
        const auto& out = apps[bi].out;
        if (std::abs(turn) < 0.3) {
          for (size_t k = 0; k < in.size(); ++k)
            AddConnector(in[k], out[std::min(k, out.size() - 1)], width);
        } else if (turn < 0) {
          AddConnector(in.back(), out.back(), width);
        } else {
          AddConnector(in.front(), out.front(), width);
        }
      }
    }
    const auto& bp = world_.segments[box_seg].polygon;
    jn.polygon = bp;
    double rad = 0.0;
    for (const auto& p : bp) rad = std::max(rad, (p - c).norm());
    jn.radius_m = rad;
    world_.junctions.push_back(jn);
  }

  int FindSegmentOfPiece(int piece) const {
    // Segments are emitted road by road, piece by piece (one per piece).
    return piece;  // the main road is road 0, emitted first
  }

  bool Clear(const Box& b) const {
    const Vec2 c(b.pose.x, b.pose.y);
    const Vec2 d = Dir(b.pose.yaw), n = Normal(b.pose.yaw);
    for (double u : {-0.5, 0.0, 0.5})
      for (double v : {-0.5, 0.0, 0.5}) {
        const Vec2 p = c + d * (u * (b.length_m + 3.0)) + n * (v * (b.width_m + 3.0));
        for (const auto& s : world_.segments)
          if (PointInPolygon(s.polygon, p)) return false;
        for (const auto& w : world_.walkways)
          if (PointInPolygon(w, p)) return false;
      }
    for (const auto& o : world_.buildings) {
      if ((Vec2(o.pose.x, o.pose.y) - c).norm() <
          0.5 * (std::max(o.length_m, o.width_m) + std::max(b.length_m, b.width_m)))
        return false;
    }
    return true;
  }

  void PlaceBuildingsAndLights() {
    static const std::array<std::array<unsigned char, 3>, 6> kFacades = {{{{150, 160, 170}},
                                                                          {{120, 130, 150}},
                                                                          {{170, 175, 180}},
                                                                          {{90, 110, 140}},
                                                                          {{140, 150, 150}},
                                                                          {{110, 100, 95}}}};
    for (size_t r = 0; r < roads_.size(); ++r) {
      const Road& road = roads_[r];
      for (int side : {+1, -1}) {
        if (!rng_.Chance(0.7)) continue;
        const double curb = side > 0 ? road.cs.CurbLeft() : road.cs.CurbRight();
        const double walk = side > 0 ? road.cs.walk_l : road.cs.walk_r;
        for (const Piece& pc : road.pieces) {
          if (pc.kind == PieceKind::kJunction) continue;
          double s = rng_.Uniform(0.0, 8.0);
          while (s < pc.length) {
            Box b;
            b.length_m = rng_.Uniform(10.0, 28.0);
            b.width_m = rng_.Uniform(8.0, 16.0);
            b.height_m = rng_.Uniform(5.0, 22.0);
            const Pose2 q = PolylinePose(pc.p, s + b.length_m / 2);
            const double setback =
                std::abs(curb) + kKerbWidth + walk + rng_.Uniform(3.0, 9.0) + b.width_m / 2;
            const Vec2 p = Vec2(q.x, q.y) + side * setback * Normal(q.yaw);
            b.pose = {p.x(), p.y(), q.yaw};
            b.bgr = kFacades[rng_.Int(static_cast<int>(kFacades.size()))];
            if (Clear(b)) world_.buildings.push_back(b);
            s += b.length_m + rng_.Uniform(2.0, 14.0);
          }
        }
      }
      // Street lights along the left kerb (or right when only that side has a sidewalk).
      const int side = road.cs.walk_l > 0 || road.cs.walk_r <= 0 ? +1 : -1;
      const double curb = side > 0 ? road.cs.CurbLeft() : road.cs.CurbRight();
      for (const Piece& pc : road.pieces) {
        if (pc.kind == PieceKind::kJunction) continue;
        for (double s = 5.0; s < pc.length; s += 28.0) {
          const Pose2 q = PolylinePose(pc.p, s);
          world_.street_lights.push_back(Vec2(q.x, q.y) + (curb + side * 0.6) * Normal(q.yaw));
        }
      }
    }
  }

  void ComputeExtent() {
    Vec2 lo(1e18, 1e18), hi(-1e18, -1e18);
    auto add = [&](const Vec2& p) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    };
    for (const auto& s : world_.segments)
      for (const auto& p : s.polygon) add(p);
    for (const auto& w : world_.walkways)
      for (const auto& p : w) add(p);
    for (const auto& b : world_.buildings) add(Vec2(b.pose.x, b.pose.y));
    world_.min_xy = lo - Vec2(20, 20);
    world_.max_xy = hi + Vec2(20, 20);
  }

  Rng& rng_;
  WorldOptions opt_;
  World world_;
  std::vector<Road> roads_;
  std::vector<JunctionSpec> junction_specs_;
  std::vector<std::pair<CrossSection, double>> pending_arm_sections_;
};

}  // namespace

World GenerateWorld(Rng& rng, const WorldOptions& options) { return Builder(rng, options).Build(); }

}  // namespace mapunc::synth
