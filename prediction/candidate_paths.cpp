#include "prediction/candidate_paths.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::prediction {
namespace {

constexpr int kMaxLanePaths = 10;
constexpr int kMaxLaneDepth = 5;
constexpr int kMaxStations = 40;  // per path: the goal spacing grows with the reach beyond this

double HorizonS(const PredictorOptions& o) { return o.future_steps * o.step_s; }

double Spacing(const Reach& r, const PredictorOptions& o) {
  // At most 2 m, so a boundary crossed by a step is always found near one of its ends.
  return std::min(std::max(o.goal_spacing_m, r.s_hi / kMaxStations), 2.0);
}

struct LaneStart {
  int lane = 0;
  size_t seg = 0;
  double w = 0.0;  // the nearest point, as a fraction of segment seg, in [0, 1]
  // The agent's projection on the lane's line (the first and last segments extended):
  // an agent past the lane's end starts where it is, not at the end behind it.
  double w_line = 0.0;
  double offset = 0.0;  // signed, agent left of the lane > 0
  double heading_diff = 0.0;
};

// Recomputes headings and curvature from the station points.
void FinishGeometry(CandidatePath* path, double spacing) {
  auto& st = path->st;
  for (size_t k = 0; k < st.size(); ++k) {
    const size_t a = k == 0 ? 0 : k - 1, b = std::min(k + 1, st.size() - 1);
    if (b > a) {
      const Eigen::Vector2d d = st[b].p - st[a].p;
      if (d.squaredNorm() > 1e-12) st[k].heading = std::atan2(d.y(), d.x());
    }
  }
  double kmax = 0.0;
  for (size_t k = 0; k < st.size(); ++k) {
    if (k > 0)
      kmax = std::max(kmax, std::abs(WrapAngle(st[k].heading - st[k - 1].heading)) / spacing);
    st[k].kappa_max = kmax;
  }
}

bool SegmentsCross(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                   const Eigen::Vector2d& b) {
  const Eigen::Vector2d r = q - p, s = b - a;
  const double den = r.x() * s.y() - r.y() * s.x();
  if (std::abs(den) < 1e-12) return false;
  const Eigen::Vector2d ap = a - p;
  const double t = (ap.x() * s.y() - ap.y() * s.x()) / den;  // along the path step
  const double u = (ap.x() * r.y() - ap.y() * r.x()) / den;  // along the boundary
  // Half-open on both so a crossing through a shared vertex counts once.
  return t > 0.0 && t <= 1.0 && u >= 0.0 && u < 1.0;
}

}  // namespace

Reach ComputeReach(const MotionState& m, bool pedestrian, const PredictorOptions& o) {
  const double T = HorizonS(o);
  const double v = m.speed_mps;
  Reach r;
  if (pedestrian) {
    r.s_lo = 0.0;
    r.s_hi = std::min(std::max(1.5 * v, v + 1.0), o.pedestrian_max_speed_mps) * T;
    return r;
  }
  const double decel_s = v * T - 0.5 * o.max_decel_mps2 * T * T;
  r.s_lo = decel_s > 0.0 ? decel_s : v * v / (2.0 * o.max_decel_mps2);
  const double v_end = std::min(v + o.max_accel_mps2 * T, std::max(o.max_speed_mps, v));
  r.s_hi = std::max(0.5 * (v + v_end) * T, r.s_lo + 1.0);
  return r;
}

void AddLanePaths(const MotionState& m, const AgentFrame& frame, const MapContext& map,
                  const Reach& reach, const PredictorOptions& o, std::vector<CandidatePath>* out) {
  const auto& lanes = map.lanes();
  if (lanes.empty()) return;
  const Eigen::Vector2d g(m.pose.x, m.pose.y);
  const double r = o.lane_search_radius_m;
  std::vector<LaneStart> starts;
  for (size_t i = 0; i < lanes.size(); ++i) {
    const Lane& lane = lanes[i];
    if (g.x() < lane.lo.x() - r || g.x() > lane.hi.x() + r || g.y() < lane.lo.y() - r ||
        g.y() > lane.hi.y() + r)
      continue;
    double best = 1e18;
    LaneStart ls;
    for (size_t k = 0; k + 1 < lane.pts.size(); ++k) {
      const Eigen::Vector2d a = lane.pts[k].p, d = lane.pts[k + 1].p - a;
      const double l2 = d.squaredNorm();
      if (l2 < 1e-12) continue;
      const double w_line = (g - a).dot(d) / l2;
      const double w = std::clamp(w_line, 0.0, 1.0);
      const double dist = (a + w * d - g).norm();
      if (dist < best) {
        best = dist;
        ls.lane = static_cast<int>(i);
        ls.seg = k;
        ls.w = w;
        const bool first_seg = k == 0, last_seg = k + 2 == lane.pts.size();
        ls.w_line = (first_seg && w_line < 0.0) || (last_seg && w_line > 1.0) ? w_line : w;
        const Eigen::Vector2d u = d / std::sqrt(l2);
        ls.offset = u.x() * (g - a).y() - u.y() * (g - a).x();
        ls.heading_diff = WrapAngle(std::atan2(d.y(), d.x()) - m.pose.yaw);
      }
    }
    if (best > r || std::abs(ls.heading_diff) > o.lane_max_heading_diff_rad) continue;
    starts.push_back(ls);
  }

  const double T = HorizonS(o);
  const double spacing = Spacing(reach, o);
  const double s_need = reach.s_hi + spacing;
  const double kappa_kin = m.yaw_rate_rps / std::max(m.speed_mps, 1.0);
  const double drv_var = 2.0 * o.driver_lateral_b_m * o.driver_lateral_b_m;
  int made = 0;

  for (const LaneStart& ls : starts) {
    // Depth-first over successors; each leaf is one lane sequence.
    struct Node {
      std::vector<UncertainPoint> pts;
      Eigen::Vector2d dir;  // of the last segment (unit)
      double length;
      int depth;
      int lane;
      double log_branch;
      // Adds a point ahead of the path's end; one behind it (a successor's start when the
      // agent is already past the junction) is left out: the path never turns back.
      void Append(const UncertainPoint& q) {
        const Eigen::Vector2d step = q.p - pts.back().p;
        if (step.dot(dir) <= 1e-3) return;
        dir = step.normalized();
        pts.push_back(q);
      }
    };
    const Lane& first = lanes[ls.lane];
    // The lane's direction where the agent joins it (that segment has a length).
    const Eigen::Vector2d start_dir = (first.pts[ls.seg + 1].p - first.pts[ls.seg].p).normalized();
    Node root;
    {
      UncertainPoint p0;
      const auto& a = first.pts[ls.seg];
      const auto& b = first.pts[ls.seg + 1];
      p0.p = a.p + ls.w_line * (b.p - a.p);
      p0.cov = a.cov.Scaled(1.0 - ls.w) + b.cov.Scaled(ls.w);
      root.pts.push_back(p0);
      root.dir = start_dir;
      // (An agent past the lane's end has nothing of it ahead.)
      for (size_t k = ls.seg + 1; k < first.pts.size(); ++k) root.Append(first.pts[k]);
      root.length =
          first.Length() - (first.s[ls.seg] + ls.w_line * (first.s[ls.seg + 1] - first.s[ls.seg]));
      root.depth = 0;
      root.lane = ls.lane;
      root.log_branch = 0.0;
    }
    std::vector<Node> stack{root};
    std::vector<Node> leaves;
    while (!stack.empty() && made + static_cast<int>(leaves.size()) < kMaxLanePaths) {
      Node n = std::move(stack.back());
      stack.pop_back();
      const auto& succ = lanes[n.lane].successors;
      if (n.length >= s_need || succ.empty() || n.depth >= kMaxLaneDepth) {
        leaves.push_back(std::move(n));
        continue;
      }
      for (int next : succ) {
        Node c = n;
        const Lane& l = lanes[next];
        for (const UncertainPoint& q : l.pts) c.Append(q);
        c.length += l.Length();
        c.depth += 1;
        c.lane = next;
        c.log_branch -= std::log(static_cast<double>(succ.size()));
        stack.push_back(std::move(c));
      }
    }
    for (Node& leaf : leaves) {
      CandidatePath path;
      path.st.reserve(static_cast<size_t>(reach.s_hi / spacing) + 2);
      path.kind = PathKind::kLane;
      const double var0 = frame.CovToAgent(leaf.pts[0].cov)
                              .Along(-std::sin(ls.heading_diff), std::cos(ls.heading_diff));
      const double b_lat0 = std::sqrt(o.driver_lateral_b_m * o.driver_lateral_b_m + 0.5 * var0);
      path.base_score = std::log(first.confidence + 1e-3) + leaf.log_branch -
                        std::abs(ls.heading_diff) / o.heading_scale_rad -
                        std::abs(ls.offset) / b_lat0;
      // Resample the lane polyline at the stations, in the agent frame.
      size_t seg = 0;
      double seg_s0 = 0.0;
      // Where the path runs past the mapped lane it goes on straight; until a segment of
      // its own gives the direction, the lane's at the start (the agent may stand at the
      // lane's very end, so that the path's first segment has no length).
      Eigen::Vector2d last_dir = start_dir;
      Cov2 last_cov = leaf.pts[0].cov;
      for (int j = 0;; ++j) {
        const double s = j * spacing;
        if (s > reach.s_hi + 1e-9) break;
        while (seg + 1 < leaf.pts.size() &&
               seg_s0 + (leaf.pts[seg + 1].p - leaf.pts[seg].p).norm() < s) {
          seg_s0 += (leaf.pts[seg + 1].p - leaf.pts[seg].p).norm();
          ++seg;
        }
        Eigen::Vector2d pg;
        Cov2 cg;
        if (seg + 1 < leaf.pts.size()) {
          const Eigen::Vector2d d = leaf.pts[seg + 1].p - leaf.pts[seg].p;
          const double len = d.norm();
          const double w = len > 0.0 ? std::clamp((s - seg_s0) / len, 0.0, 1.0) : 0.0;
          pg = leaf.pts[seg].p + w * d;
          cg = leaf.pts[seg].cov.Scaled(1.0 - w) + leaf.pts[seg + 1].cov.Scaled(w);
          if (len > 0.0) last_dir = d / len;
          last_cov = cg;
        } else {
          // Past the end of the mapped lane: continue straight along its last direction.
          pg = leaf.pts.back().p + (s - seg_s0) * last_dir;
          cg = last_cov;
        }
        Station st;
        const Eigen::Vector2d lane_pt = frame.ToAgent(pg);
        const Eigen::Vector2d dir = frame.ToAgent(pg + last_dir) - lane_pt;
        const Eigen::Vector2d nrm(-dir.y(), dir.x());
        const Cov2 ca = frame.CovToAgent(cg);
        st.map_var_lat = ca.Along(nrm.x(), nrm.y());
        // Precision-weighted fusion of the lane and the kinematic extrapolation,
        // laterally: a lane the mapper is unsure of pulls less.
        Eigen::Vector2d kin;
        if (std::abs(kappa_kin) < 1e-6) {
          kin = {s, 0.0};
        } else {
          kin = {std::sin(kappa_kin * s) / kappa_kin, (1.0 - std::cos(kappa_kin * s)) / kappa_kin};
        }
        const double t = std::min(T, s / std::max(m.speed_mps, 1.0));
        const double sk = o.kinematic_sigma0_m + o.kinematic_sigma_growth * t * t;
        const double var_lane = st.map_var_lat + drv_var;
        const double w = var_lane / (var_lane + sk * sk);
        st.p = lane_pt + nrm * (w * (kin - lane_pt).dot(nrm));
        st.s = s;
        // Headings follow from the fused points (FinishGeometry).
        path.st.push_back(st);
      }
      // Station arc lengths follow the lane; the fused points differ slightly. Fine for goals.
      FinishGeometry(&path, spacing);
      out->push_back(std::move(path));
      ++made;
    }
    if (made >= kMaxLanePaths) break;
  }
}

void AddKinematicPaths(const MotionState& m, const Reach& reach, const PredictorOptions& o,
                       std::vector<CandidatePath>* out) {
  const double spacing = Spacing(reach, o);
  const double v = std::max(m.speed_mps, 1.0);
  for (double dw : {-0.2, -0.1, 0.0, 0.1, 0.2}) {
    CandidatePath path;
    path.st.reserve(static_cast<size_t>(reach.s_hi / spacing) + 2);
    path.kind = PathKind::kKinematic;
    path.base_score = std::log(o.kinematic_prior) - std::abs(dw) / o.yaw_rate_scale_rps;
    const double kappa = (m.yaw_rate_rps + dw) / v;
    // Walk the arc by rotating the heading a fixed angle per station.
    const double cd = std::cos(kappa * spacing), sd = std::sin(kappa * spacing);
    double hc = 1.0, hs = 0.0;  // cos, sin of the heading at station j
    for (int j = 0;; ++j) {
      const double s = j * spacing;
      if (s > reach.s_hi + 1e-9) break;
      Station st;
      st.s = s;
      st.heading = kappa * s;
      st.p = std::abs(kappa) < 1e-6 ? Eigen::Vector2d(s, 0.0)
                                    : Eigen::Vector2d(hs / kappa, (1.0 - hc) / kappa);
      st.kappa_max = std::abs(kappa);
      path.st.push_back(st);
      const double nc = hc * cd - hs * sd;
      hs = hs * cd + hc * sd;
      hc = nc;
    }
    out->push_back(std::move(path));
  }
}

void AddWalkPaths(const MotionState& m, const Reach& reach, const PredictorOptions& o,
                  std::vector<CandidatePath>* out) {
  const double spacing = std::max(0.25, reach.s_hi / kMaxStations);
  for (double dh : {0.0, -0.3, 0.3, -0.7, 0.7, -1.4, 1.4, kPi}) {
    CandidatePath path;
    path.st.reserve(static_cast<size_t>(reach.s_hi / spacing) + 2);
    path.kind = PathKind::kWalk;
    path.base_score = std::log(o.kinematic_prior) - std::abs(dh) / 0.5;
    for (int j = 0;; ++j) {
      const double s = j * spacing;
      if (s > reach.s_hi + 1e-9) break;
      Station st;
      st.s = s;
      st.heading = dh;
      st.p = {s * std::cos(dh), s * std::sin(dh)};
      path.st.push_back(st);
    }
    out->push_back(std::move(path));
  }
}

void ScoreRoad(const AgentFrame& frame, const MapContext& map, const PredictorOptions& o,
               CandidatePath* path) {
  if (map.segments().empty() || path->st.empty()) return;
  const auto& segs = map.segments();
  // Every boundary element the path comes near, on its own: the true line lies
  // at a Laplace-distributed distance from its mean (scale b along the normal,
  // plus the floor), and exists with probability c. The path is blocked by it
  // once it has gone past the true line, so
  //   P(not blocked up to station k) = 1 - c + c F(d_min; b),
  // d_min = the smallest signed distance to the mean line so far (negative once
  // crossed, by crossing parity). The agent is on the road now, so each term is
  // conditioned on the start: divided by the same expression at the start
  // position (an element not near the start has 1 there). A boundary the mapper
  // put under the agent therefore blocks the paths that go further out by
  // exp(-excess / b) rather than outright, and an unsure one (large b) less.
  struct Tracked {
    int element;
    bool crossed;       // odd number of crossings so far
    int cross_seg;      // the segment crossed last (distance once out of reach)
    double d_min;       // running minimum of the signed distance (m)
    double b;           // Laplace scale at that point
    double confidence;  // c
    double keep_start;  // 1 - c + c F(d0; b0) at the start, 1 if not near it
    double ratio;       // min(1, (1 - c + c F(d_min; b)) / keep_start)
  };
  Tracked tracked[16];
  int n_tracked = 0;
  auto find = [&](int element) -> Tracked* {
    for (int t = 0; t < n_tracked; ++t)
      if (tracked[t].element == element) return &tracked[t];
    if (n_tracked == 16) return nullptr;  // more than 16 boundaries along one path: ignore the rest
    tracked[n_tracked] = {element, false, -1, 1e18, 1.0, 1.0, 1.0, 1.0};
    return &tracked[n_tracked++];
  };
  auto keep = [](double d, double b, double c) { return 1.0 - c + c * LaplaceCdf(d, b); };
  auto scale_at = [&](int i, double w) {
    const BoundarySegment& sg = segs[i];
    const double var = (1.0 - w) * sg.var_n_a + w * sg.var_n_b;
    return LaplaceScaleOfSigma(std::sqrt(std::max(0.0, var))) + o.boundary_floor_b_m;
  };
  auto distance2 = [&](int i, const Eigen::Vector2d& g, double* w) {
    const BoundarySegment& sg = segs[i];
    const Eigen::Vector2d ag = g - sg.a;
    const double along = std::clamp(ag.dot(sg.unit), 0.0, sg.length);
    *w = sg.length > 0.0 ? along / sg.length : 0.0;
    return (ag - along * sg.unit).squaredNorm();
  };
  // The nearest boundary segment in this cell (among the close ones, and the cell's nearest).
  struct Near {
    int seg = -1;
    double d2 = 1e18, w = 0.0;
  };
  auto nearest = [&](const MapContext::Cell* cell, const Eigen::Vector2d& g) {
    Near best;
    if (!cell) return best;
    double w = 0.0;
    for (int i : cell->close) {
      const double d2 = distance2(i, g, &w);
      if (d2 < best.d2) best = {i, d2, w};
    }
    if (best.seg < 0 && cell->nearest >= 0) {
      best.d2 = distance2(cell->nearest, g, &best.w);
      best.seg = cell->nearest;
    }
    return best;
  };
  auto update = [&](Tracked* t, double d, int seg, double w) {
    if (d >= t->d_min) return;
    t->d_min = d;
    t->b = scale_at(seg, w);
    t->confidence = segs[seg].confidence;
    // Far on the agent's side (F > 1 - 1e-4): nothing to pay, no need to evaluate.
    t->ratio = d > 9.0 * t->b ? 1.0 : std::min(1.0, keep(d, t->b, t->confidence) / t->keep_start);
  };

  Eigen::Vector2d prev = frame.ToGlobal(path->st[0].p);
  const MapContext::Cell* prev_cell = map.CellAt(prev);
  {
    // At the start, every element near the agent (the evidence that it is on the road).
    if (prev_cell) {
      auto start = [&](int i) {
        double w = 0.0;
        Tracked* t = find(segs[i].element);
        if (t) update(t, std::sqrt(distance2(i, prev, &w)), i, w);
      };
      for (int i : prev_cell->close) start(i);
      if (prev_cell->nearest >= 0) start(prev_cell->nearest);
    }
    for (int t = 0; t < n_tracked; ++t) {
      tracked[t].keep_start =
          std::max(1e-300, keep(tracked[t].d_min, tracked[t].b, tracked[t].confidence));
      tracked[t].ratio = 1.0;
    }
  }
  path->st[0].log_road = 0.0;
  double log_min = 0.0;
  for (size_t k = 1; k < path->st.size(); ++k) {
    const Eigen::Vector2d g = frame.ToGlobal(path->st[k].p);
    const MapContext::Cell* cell = map.CellAt(g);
    // Crossings: a segment crossed by this step passes within half a step of
    // one of its ends, so it is in the close list of one of the two cells.
    auto test_crossing = [&](int i) {
      const BoundarySegment& sg = segs[i];
      const Eigen::Vector2d ag = g - sg.a, ap = prev - sg.a;
      const double side_g = sg.unit.x() * ag.y() - sg.unit.y() * ag.x();
      const double side_p = sg.unit.x() * ap.y() - sg.unit.y() * ap.x();
      if ((side_g > 0.0) != (side_p > 0.0) && SegmentsCross(prev, g, sg.a, sg.b)) {
        Tracked* t = find(sg.element);
        if (!t) return;
        t->crossed = !t->crossed;
        t->cross_seg = i;
      }
    };
    if (cell)
      for (int i : cell->close) test_crossing(i);
    if (prev_cell && prev_cell != cell)
      for (int i : prev_cell->close)
        if (!cell || std::find(cell->close.begin(), cell->close.end(), i) == cell->close.end())
          test_crossing(i);
    // The nearest boundary is followed exactly; elements crossed before, by
    // their distance to the segment crossed (a farther, uncrossed one matters
    // less than the nearest and is picked up when it becomes the nearest).
    const Near nb = nearest(cell, g);
    int nearest_element = -1;
    if (nb.seg >= 0) {
      Tracked* t = find(segs[nb.seg].element);
      if (t) {
        nearest_element = t->element;
        if (t->crossed || t->d_min < 0.0 || nb.d2 < t->d_min * t->d_min) {
          const double dist = std::sqrt(nb.d2);
          update(t, t->crossed ? -dist : dist, nb.seg, nb.w);
        }
      }
    }
    double p = 1.0;
    for (int t = 0; t < n_tracked; ++t) {
      Tracked& tr = tracked[t];
      if (tr.crossed && tr.cross_seg >= 0 && tr.element != nearest_element) {
        double w = 0.0;
        update(&tr, -std::sqrt(distance2(tr.cross_seg, g, &w)), tr.cross_seg, w);
      }
      p *= tr.ratio;
    }
    if (p < 1.0) log_min = std::min(log_min, std::log(std::max(p, o.road_probability_floor)));
    path->st[k].log_road = log_min;
    if (p <= o.road_probability_floor) {
      // At the floor: the running minimum cannot change any more.
      for (size_t j = k + 1; j < path->st.size(); ++j) path->st[j].log_road = log_min;
      return;
    }
    prev = g;
    prev_cell = cell;
  }
}

Station SampleAt(const CandidatePath& path, double s) {
  const auto& st = path.st;
  if (st.empty()) return Station{};
  if (s <= st.front().s) return st.front();
  if (s >= st.back().s) {
    Station e = st.back();
    const double ds = s - e.s;
    e.p += ds * Eigen::Vector2d(std::cos(e.heading), std::sin(e.heading));
    e.s = s;
    return e;
  }
  // Stations are evenly spaced from s = 0: start at the index that spacing gives.
  const size_t n = st.size();
  const double ds = st[1].s - st[0].s;
  size_t i = ds > 1e-9 ? std::min(n - 2, static_cast<size_t>(std::max(0.0, s - st[0].s) / ds)) : 0;
  while (i + 2 < n && st[i + 1].s < s) ++i;
  while (i > 0 && st[i].s > s) --i;
  const auto it = st.begin() + static_cast<long>(i + 1);
  const Station& b = *it;
  const Station& a = *(it - 1);
  const double w = (s - a.s) / std::max(1e-9, b.s - a.s);
  Station r = a;
  r.p = a.p + w * (b.p - a.p);
  double dh = b.heading - a.heading;  // neighbouring stations: at most one turn apart
  if (dh > kPi) dh -= 2.0 * kPi;
  if (dh < -kPi) dh += 2.0 * kPi;
  r.heading = a.heading + w * dh;
  r.s = s;
  r.map_var_lat = a.map_var_lat + w * (b.map_var_lat - a.map_var_lat);
  return r;
}

}  // namespace mapunc::prediction
