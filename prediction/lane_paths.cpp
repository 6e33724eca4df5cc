// Lane paths of one agent: the lanes it may be on (start lanes), how well its recent
// motion agrees with each, every lane sequence through the graph from there, and the
// stations of each sequence fused laterally with the kinematic extrapolation.
#include <algorithm>
#include <cmath>

#include "prediction/candidate_paths.hpp"
#include "prediction/motion_state.hpp"
#include "prediction/path_stations.hpp"
#include "prediction/shared_lane_shift.hpp"

namespace mapunc::prediction {
namespace {

constexpr int kMaxLanePaths = 10;
constexpr int kMaxLaneDepth = 5;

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

// Where a point lies against a lane: the nearest point of its line (first and last
// segments extended), as segment and fraction.
struct Projection {
  size_t seg = 0;
  double w = 0.0, w_line = 0.0, dist = 1e18, offset = 0.0;
};

Projection Project(const Lane& lane, const Eigen::Vector2d& g) {
  Projection best;
  for (size_t k = 0; k + 1 < lane.pts.size(); ++k) {
    const Eigen::Vector2d a = lane.pts[k].p, d = lane.pts[k + 1].p - a;
    const double l2 = d.squaredNorm();
    if (l2 < 1e-12) continue;
    const double w_line = (g - a).dot(d) / l2;
    const double w = std::clamp(w_line, 0.0, 1.0);
    const double dist = (a + w * d - g).norm();
    if (dist < best.dist) {
      best.dist = dist;
      best.seg = k;
      best.w = w;
      const bool first_seg = k == 0, last_seg = k + 2 == lane.pts.size();
      best.w_line = (first_seg && w_line < 0.0) || (last_seg && w_line > 1.0) ? w_line : w;
      const Eigen::Vector2d u = d / std::sqrt(l2);
      best.offset = u.x() * (g - a).y() - u.y() * (g - a).x();
    }
  }
  return best;
}

std::vector<LaneStart> FindLaneStarts(const MotionState& m, const MapContext& map,
                                      const PredictorOptions& o) {
  const Eigen::Vector2d g(m.pose.x, m.pose.y);
  const double r = o.lane_search_radius_m;
  std::vector<LaneStart> starts;
  const auto& lanes = map.lanes();
  for (size_t i = 0; i < lanes.size(); ++i) {
    const Lane& lane = lanes[i];
    if (g.x() < lane.lo.x() - r || g.x() > lane.hi.x() + r || g.y() < lane.lo.y() - r ||
        g.y() > lane.hi.y() + r)
      continue;
    const Projection p = Project(lane, g);
    if (p.dist > r) continue;
    const Eigen::Vector2d d = lane.pts[p.seg + 1].p - lane.pts[p.seg].p;
    LaneStart ls;
    ls.lane = static_cast<int>(i);
    ls.seg = p.seg;
    ls.w = p.w;
    ls.w_line = p.w_line;
    ls.offset = p.offset;
    ls.heading_diff = WrapAngle(std::atan2(d.y(), d.x()) - m.pose.yaw);
    if (std::abs(ls.heading_diff) > o.lane_max_heading_diff_rad) continue;
    starts.push_back(ls);
  }
  return starts;
}

// How well the agent's recent poses (now, and back to lane_match_history_s) agree with
// following this lane, as a log-likelihood against the kinematic hypothesis, which
// explains the same poses by construction (its peak density, b_driver per pose). The
// lateral offsets: the lane's error is one shift shared by the poses, of the map's scale
// at the agent (shared_lane_shift.hpp), so a lane the mapper is unsure of pays for its
// vagueness once and still fits an agent driving parallel to it, while one the agent has
// not followed (offsets changing over the last second) does not. Headings: -|Δheading| /
// heading_scale per pose. Both averaged over the poses (consecutive poses of one track are
// not independent evidence).
struct LaneMatch {
  double log_match = 0.0;
  double shift_m = 0.0;  // where the lane lies, as the agent's offsets say (left > 0)
};

LaneMatch MatchRecentMotion(const Lane& lane, const MotionState& m, const PredictorOptions& o) {
  if (m.num_recent == 0) return {};
  std::vector<double> offsets;
  offsets.reserve(m.num_recent);
  double heading = 0.0, b_map = 0.0;
  for (int j = 0; j < m.num_recent; ++j) {
    const Pose2& q = m.recent[j];
    const Projection p = Project(lane, Eigen::Vector2d(q.x, q.y));
    const auto& a = lane.pts[p.seg];
    const auto& b = lane.pts[p.seg + 1];
    const Eigen::Vector2d u = (b.p - a.p).normalized();
    if (j == 0) {
      const double var = (a.cov.Scaled(1.0 - p.w) + b.cov.Scaled(p.w)).Along(-u.y(), u.x());
      b_map = LaplaceScaleOfSigma(std::sqrt(std::max(0.0, var)));
    }
    offsets.push_back(p.offset);
    heading -= std::abs(WrapAngle(std::atan2(u.y(), u.x()) - q.yaw)) / o.heading_scale_rad;
  }
  // The shared shift is the map's error plus the driver's steady offset from the lane
  // centre (real drivers keep to one side of a wide lane, or drive beside a mapped one);
  // the sum's scale by its variance.
  const double b_shift = std::hypot(b_map, o.driver_offset_b_m);
  const SharedLaneShift shift = EstimateSharedLaneShift(offsets, b_shift, o.driver_lateral_b_m);
  const double n = m.num_recent;
  return {(shift.log_evidence + heading) / n, shift.mean_m};
}

// One lane sequence from a start: the points ahead of the agent, in order.
struct LaneSequence {
  std::vector<UncertainPoint> pts;
  Eigen::Vector2d dir;  // of the last segment (unit)
  double length = 0.0;
  int depth = 0;
  int lane = 0;
  double log_branch = 0.0;
  bool map_ends = false;  // its last lane has no successor: the map says nothing beyond
  // Adds a point ahead of the path's end; one behind it (a successor's start when the
  // agent is already past the junction) is left out: the path never turns back.
  void Append(const UncertainPoint& q) {
    const Eigen::Vector2d step = q.p - pts.back().p;
    if (step.dot(dir) <= 1e-3) return;
    dir = step.normalized();
    pts.push_back(q);
  }
};

// Depth-first through the lane graph from the start; each leaf is one sequence.
std::vector<LaneSequence> ExpandSequences(const MapContext& map, const LaneStart& ls, double s_need,
                                          int max_leaves) {
  const auto& lanes = map.lanes();
  const Lane& first = lanes[ls.lane];
  LaneSequence root;
  UncertainPoint p0;
  const auto& a = first.pts[ls.seg];
  const auto& b = first.pts[ls.seg + 1];
  p0.p = a.p + ls.w_line * (b.p - a.p);
  p0.cov = a.cov.Scaled(1.0 - ls.w) + b.cov.Scaled(ls.w);
  root.pts.push_back(p0);
  root.dir = (b.p - a.p).normalized();
  // (An agent past the lane's end has nothing of it ahead.)
  for (size_t k = ls.seg + 1; k < first.pts.size(); ++k) root.Append(first.pts[k]);
  root.length =
      first.Length() - (first.s[ls.seg] + ls.w_line * (first.s[ls.seg + 1] - first.s[ls.seg]));
  root.lane = ls.lane;
  std::vector<LaneSequence> stack{root}, leaves;
  while (!stack.empty() && static_cast<int>(leaves.size()) < max_leaves) {
    LaneSequence n = std::move(stack.back());
    stack.pop_back();
    const auto& succ = lanes[n.lane].successors;
    if (n.length >= s_need || succ.empty() || n.depth >= kMaxLaneDepth) {
      n.map_ends = succ.empty();
      leaves.push_back(std::move(n));
      continue;
    }
    for (int next : succ) {
      LaneSequence c = n;
      const Lane& l = lanes[next];
      for (const UncertainPoint& q : l.pts) c.Append(q);
      c.length += l.Length();
      c.depth += 1;
      c.lane = next;
      c.log_branch -= std::log(static_cast<double>(succ.size()));
      stack.push_back(std::move(c));
    }
  }
  return leaves;
}

// The stations of one sequence in the agent frame, each fusing the lane point (moved
// sideways by the lane's estimated shift) and the kinematic extrapolation laterally by
// precision: a lane the mapper is unsure of pulls less.
void FusedStations(const LaneSequence& leaf, const Eigen::Vector2d& start_dir, double shift_m,
                   const MotionState& m, const AgentFrame& frame, const Reach& reach,
                   const PredictorOptions& o, CandidatePath* path) {
  const double T = HorizonS(o);
  const double spacing = StationSpacing(reach, o);
  const double kappa_kin = HorizonYawRate(m, o) / std::max(m.speed_mps, 1.0);
  const double drv_var = 2.0 * o.driver_lateral_b_m * o.driver_lateral_b_m;
  path->st.reserve(static_cast<size_t>(reach.s_hi / spacing) + 2);
  size_t seg = 0;
  double seg_s0 = 0.0;
  // Where the path runs past the mapped lane it goes on straight; until a segment of its
  // own gives the direction, the lane's at the start (the agent may stand at the lane's
  // very end, so that the path's first segment has no length).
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
      // Past the end of the mapped lane: straight on along its last direction, where
      // nothing says the road does, so the lane's lateral spread grows with the distance
      // past its end and the fusion below hands the station to the kinematic
      // extrapolation within a few metres.
      pg = leaf.pts.back().p + (s - seg_s0) * last_dir;
      // (A sequence cut at the search depth runs on straight as before: the map goes on.)
      const double spread = leaf.map_ends ? o.lane_end_spread_per_m * (s - seg_s0) : 0.0;
      cg = last_cov + Cov2{spread * spread, 0.0, spread * spread};
    }
    Station st;
    const Eigen::Vector2d on_lane = frame.ToAgent(pg);
    const Eigen::Vector2d dir = frame.ToAgent(pg + last_dir) - on_lane;
    const Eigen::Vector2d nrm(-dir.y(), dir.x());
    const Eigen::Vector2d lane_pt = on_lane + shift_m * nrm;
    st.map_var_lat = frame.CovToAgent(cg).Along(nrm.x(), nrm.y());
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
    path->st.push_back(st);
  }
  // The agent travels the fused points, not the lane's polyline: a lane whose vertices
  // wiggle about where it runs (an online map's) is longer than the road, and arc length
  // along it would put every goal and trajectory short of where that speed takes the agent.
  for (size_t k = 1; k < path->st.size(); ++k)
    path->st[k].s = path->st[k - 1].s + (path->st[k].p - path->st[k - 1].p).norm();
  FinishGeometry(path, spacing);
}

}  // namespace

void AddLanePaths(const MotionState& m, const AgentFrame& frame, const MapContext& map,
                  const Reach& reach, const PredictorOptions& o, std::vector<CandidatePath>* out) {
  if (map.lanes().empty()) return;
  const double s_need = reach.s_hi + StationSpacing(reach, o);
  int made = 0;
  for (const LaneStart& ls : FindLaneStarts(m, map, o)) {
    const Lane& first = map.lanes()[ls.lane];
    // Prior of following this lane: it exists (detection score x class probability) and
    // the agent's recent motion agrees with it.
    const LaneMatch match = MatchRecentMotion(first, m, o);
    const double prior = std::log(first.confidence + 1e-3) + match.log_match;
    const Eigen::Vector2d start_dir = (first.pts[ls.seg + 1].p - first.pts[ls.seg].p).normalized();
    for (const LaneSequence& leaf : ExpandSequences(map, ls, s_need, kMaxLanePaths - made)) {
      CandidatePath path;
      path.kind = PathKind::kLane;
      path.base_score = prior + leaf.log_branch;
      FusedStations(leaf, start_dir, match.shift_m, m, frame, reach, o, &path);
      out->push_back(std::move(path));
      ++made;
    }
    if (made >= kMaxLanePaths) break;
  }
}

}  // namespace mapunc::prediction
