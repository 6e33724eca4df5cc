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
  double w = 0.0;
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
      const double w = std::clamp((g - a).dot(d) / l2, 0.0, 1.0);
      const double dist = (a + w * d - g).norm();
      if (dist < best) {
        best = dist;
        ls.lane = static_cast<int>(i);
        ls.seg = k;
        ls.w = w;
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
      double length;
      int depth;
      int lane;
      double log_branch;
    };
    const Lane& first = lanes[ls.lane];
    Node root;
    {
      UncertainPoint p0;
      const auto& a = first.pts[ls.seg];
      const auto& b = first.pts[ls.seg + 1];
      p0.p = a.p + ls.w * (b.p - a.p);
      p0.cov = a.cov.Scaled(1.0 - ls.w) + b.cov.Scaled(ls.w);
      root.pts.push_back(p0);
      for (size_t k = ls.seg + 1; k < first.pts.size(); ++k) root.pts.push_back(first.pts[k]);
      root.length =
          first.Length() - (first.s[ls.seg] + ls.w * (first.s[ls.seg + 1] - first.s[ls.seg]));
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
        for (size_t k = 0; k < l.pts.size(); ++k)
          if ((l.pts[k].p - c.pts.back().p).norm() > 1e-3) c.pts.push_back(l.pts[k]);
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
      Eigen::Vector2d last_dir(1.0, 0.0);
      Cov2 last_cov;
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
  bool inside = true;  // the agent starts on the road
  double p_min = 1.0;
  double log_min = 0.0;
  const double p_floor = o.road_probability_floor;
  Eigen::Vector2d prev = frame.ToGlobal(path->st[0].p);
  const MapContext::Cell* prev_cell = map.CellAt(prev);
  path->st[0].log_road = 0.0;
  auto distance2 = [&](int i, const Eigen::Vector2d& g, double* w) {
    const BoundarySegment& sg = segs[i];
    const Eigen::Vector2d ag = g - sg.a;
    const double along = std::clamp(ag.dot(sg.unit), 0.0, sg.length);
    *w = sg.length > 0.0 ? along / sg.length : 0.0;
    return (ag - along * sg.unit).squaredNorm();
  };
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
      if ((side_g > 0.0) != (side_p > 0.0) && SegmentsCross(prev, g, sg.a, sg.b)) inside = !inside;
    };
    if (cell)
      for (int i : cell->close) test_crossing(i);
    if (prev_cell && prev_cell != cell)
      for (int i : prev_cell->close)
        if (!cell || std::find(cell->close.begin(), cell->close.end(), i) == cell->close.end())
          test_crossing(i);
    // The nearest boundary: exact among the close ones, else the cell's nearest.
    double best2 = 1e18, best_w = 0.0, w = 0.0;
    int best_i = -1;
    if (cell) {
      for (int i : cell->close) {
        const double d2 = distance2(i, g, &w);
        if (d2 < best2) best2 = d2, best_w = w, best_i = i;
      }
      if (best_i < 0 && cell->nearest >= 0) {
        best2 = distance2(cell->nearest, g, &best_w);
        best_i = cell->nearest;
      }
    }
    double p_in = 1.0;
    if (best_i >= 0) {
      // P(the true boundary lies beyond this point), integrating its Laplace
      // spread along the boundary normal.
      const BoundarySegment& sg = segs[best_i];
      const double var = (1.0 - best_w) * sg.var_n_a + best_w * sg.var_n_b;
      const double b = LaplaceScaleOfSigma(std::sqrt(std::max(0.0, var))) + o.boundary_floor_b_m;
      const double dist = std::sqrt(best2);
      if (!inside || dist < 30.0 * b) {
        const double f = LaplaceCdf(inside ? dist : -dist, b);
        p_in = 1.0 - sg.confidence * (1.0 - f);
      }
    } else if (!inside) {
      p_in = 0.0;  // crossed and left every boundary behind: off the road
    }
    if (p_in < p_min) {
      p_min = std::max(p_in, p_floor);
      log_min = std::log(p_min);
    }
    path->st[k].log_road = log_min;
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
  const auto it =
      std::upper_bound(st.begin(), st.end(), s, [](double v, const Station& x) { return v < x.s; });
  const Station& b = *it;
  const Station& a = *(it - 1);
  const double w = (s - a.s) / std::max(1e-9, b.s - a.s);
  Station r = a;
  r.p = a.p + w * (b.p - a.p);
  r.heading = a.heading + w * WrapAngle(b.heading - a.heading);
  r.s = s;
  r.map_var_lat = a.map_var_lat + w * (b.map_var_lat - a.map_var_lat);
  return r;
}

}  // namespace mapunc::prediction
