#include "prediction/goal_predictor.hpp"

#include <algorithm>
#include <cmath>

#include "prediction/candidate_paths.hpp"
#include "prediction/mode_selection.hpp"
#include "prediction/motion_state.hpp"

namespace mapunc::prediction {
namespace {

constexpr double kFeasibleRoadProbability = 0.02;

struct Goal {
  int path = 0;
  int station = 0;
  double score = 0.0;
  Eigen::Vector2d end;
  bool off_road = false;  // its path leaves the road for sure: only used to fill up
};

// Arc length at time t of a smooth profile from speed v (acceleration a0 at
// t = 0) that reaches s_goal at T: a cubic in t; if it would need to reverse,
// a constant deceleration to a stop at s_goal.
class SpeedProfile {
 public:
  SpeedProfile(double v, double a0, double s_goal, double T) : v_(v), s_goal_(s_goal) {
    c2_ = 0.5 * a0;
    c3_ = (s_goal - v * T - c2_ * T * T) / (T * T * T);
    // Minimum of v(t) = v + 2 c2 t + 3 c3 t^2 over [0, T].
    double vmin = std::min(v, v + 2.0 * c2_ * T + 3.0 * c3_ * T * T);
    if (c3_ > 0.0) {
      const double tm = -c2_ / (3.0 * c3_);
      if (tm > 0.0 && tm < T) vmin = std::min(vmin, v + 2.0 * c2_ * tm + 3.0 * c3_ * tm * tm);
    }
    if (vmin < 0.0) {
      if (s_goal >= 0.5 * v * T) {
        // A constant acceleration reaches s_goal at T without reversing.
        c2_ = (s_goal - v * T) / (T * T);
        c3_ = 0.0;
      } else {
        // Brake to a stop exactly at s_goal, before T.
        stop_ = true;
        decel_ = s_goal > 1e-6 ? v * v / (2.0 * s_goal) : 0.0;
        t_stop_ = decel_ > 0.0 ? v / decel_ : 0.0;
      }
    }
  }
  double At(double t) const {
    if (!stop_) return v_ * t + c2_ * t * t + c3_ * t * t * t;
    if (t >= t_stop_) return s_goal_;
    return v_ * t - 0.5 * decel_ * t * t;
  }

 private:
  double v_, s_goal_, c2_ = 0.0, c3_ = 0.0;
  bool stop_ = false;
  double t_stop_ = 0.0, decel_ = 0.0;
};

bool FinitePrediction(const AgentPrediction& p) {
  for (const auto& m : p.modes) {
    if (!std::isfinite(m.probability)) return false;
    for (const auto& s : m.steps)
      if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.b_x) ||
          !std::isfinite(s.b_y))
        return false;
  }
  return true;
}

}  // namespace

AgentPrediction GoalPredictor::Predict(const AgentTrack& track, const MapContext& map,
                                       PredictionDebug* debug) const {
  const PredictorOptions& o = options_;
  AgentPrediction pred;
  pred.agent_id = track.id;
  pred.cls = track.cls;
  if (track.history.empty()) return pred;
  const MotionState m = EstimateMotion(track, o);
  const AgentFrame frame(m.pose);
  const bool pedestrian = track.cls == AgentClass::kPedestrian;
  const Reach reach = ComputeReach(m, pedestrian, o);
  const double T = o.future_steps * o.step_s;

  std::vector<CandidatePath> paths;
  if (pedestrian) {
    AddWalkPaths(m, reach, o, &paths);
  } else {
    AddLanePaths(m, frame, map, reach, o, &paths);
    AddKinematicPaths(m, reach, o, &paths);
    for (auto& p : paths) ScoreRoad(frame, map, o, &p);
    AddStationaryPath(&paths);
  }
  // Staying put against moving: as likely as the history says (vehicles; a walk's
  // stations already start at the pedestrian).
  const double p_stay = pedestrian ? 0.0
                                   : o.stationary_max_probability *
                                         std::exp(-std::max(m.speed_mps, m.history_speed_mps) /
                                                  o.stationary_speed_scale_mps);
  const double log_stay = std::log(std::max(p_stay, 1e-12));
  const double log_move = std::log(std::max(1.0 - p_stay, 1e-12));

  // Score every station of every path as a goal.
  const double v = m.speed_mps;
  const double a_pref = 0.5 * m.accel_mps2;
  // Goals whose path stays on the road with less than this probability are only
  // used when nothing else is left.
  const double log_feasible =
      std::log(std::max(kFeasibleRoadProbability, o.road_probability_floor));
  std::vector<Goal> goals;
  goals.reserve(paths.size() * 64);
  for (size_t pi = 0; pi < paths.size(); ++pi) {
    const CandidatePath& p = paths[pi];
    if (p.kind == PathKind::kStationary) {
      goals.push_back({static_cast<int>(pi), 0, log_stay, p.st[0].p, false});
      continue;
    }
    for (size_t k = 0; k < p.st.size(); ++k) {
      const Station& st = p.st[k];
      if (st.s < reach.s_lo - 1e-9 || st.s > reach.s_hi + 1e-9) continue;
      double score = p.base_score + o.road_weight * st.log_road + log_move;
      if (pedestrian) {
        score -= std::abs(st.s / T - v) / 0.5;
      } else {
        const double a_req = 2.0 * (st.s - v * T) / (T * T);
        const double a_need = st.s < 0.5 * v * T && st.s > 1e-6 ? -v * v / (2.0 * st.s) : a_req;
        if (a_need < -o.max_decel_mps2 - 1e-9 || a_need > o.max_accel_mps2 + 1e-9) continue;
        // Asymmetric Laplace: braking harder than observed is more common (stop
        // lines, junctions, leaders) than accelerating harder.
        const double da = a_req - a_pref;
        score -= da < 0.0 ? -da / o.brake_scale_mps2 : da / o.accel_scale_mps2;
        const double v_avg = st.s / T;
        const double excess = st.kappa_max * v_avg * v_avg - o.max_lateral_accel_mps2;
        if (excess > 0.0) score -= excess / o.accel_scale_mps2;
      }
      const bool off_road = st.log_road < log_feasible;
      goals.push_back({static_cast<int>(pi), static_cast<int>(k), score, st.p, off_road});
    }
  }
  if (goals.empty()) {  // cannot happen with a kinematic path, but never return nothing
    pred = PredictConstantVelocity(track, o);
    return pred;
  }

  // The modes (mode_selection.hpp). Pedestrians: always greedy, with discs half as wide
  // (their walks fan out from one point, and a walk is slow); coverage needs goal scores
  // that are a distribution fitted to real motion, which the walks' are not (on real
  // tracks it put their modes farther from the truth, docs/predictor.md).
  std::vector<ModeCandidate> candidates;
  candidates.reserve(goals.size());
  for (const Goal& g : goals) candidates.push_back({g.score, g.end, g.off_road});
  const SelectedModes selected =
      pedestrian
          ? SelectModes(candidates, o.num_modes, 0.5 * o.nms_radius_m, ModeSelection::kGreedy)
          : SelectModes(candidates, o.num_modes, o.nms_radius_m, o.mode_selection,
                        o.goal_spacing_m);
  std::vector<int> chosen = selected.goals;
  while (static_cast<int>(chosen.size()) < o.num_modes) chosen.push_back(chosen.back());
  if (debug) {
    debug->kinds.clear();
    debug->base_scores.clear();
    debug->chosen.clear();
    for (const auto& p : paths) {
      debug->kinds.push_back(static_cast<int>(p.kind));
      debug->base_scores.push_back(p.base_score);
    }
    for (int c : chosen) {
      const Goal& g = goals[c];
      const Station& st = paths[g.path].st[g.station];
      debug->chosen.push_back({g.path, st.s, g.score, st.log_road, g.off_road});
    }
  }

  // Probabilities: the weight each mode covers (coverage), or the softmax of the chosen
  // goals' scores (greedy, or when the covered weight is nil).
  std::vector<double> w;
  double sum = 0.0;
  for (size_t i = 0; i < selected.covered_mass.size(); ++i) {
    w.push_back(selected.covered_mass[i]);
    sum += w.back();
  }
  w.resize(chosen.size(), 0.0);  // repeated last mode (fewer goals than modes): no weight
  if (!(sum > 0.0)) {
    double top = -1e300;
    for (int c : chosen) top = std::max(top, goals[c].score);
    sum = 0.0;
    for (size_t i = 0; i < chosen.size(); ++i)
      sum += w[i] = std::exp((goals[chosen[i]].score - top) / o.probability_temperature);
  }

  for (size_t i = 0; i < chosen.size(); ++i) {
    const Goal& g = goals[chosen[i]];
    const CandidatePath& p = paths[g.path];
    const double s_goal = p.st[g.station].s;
    const double a0 =
        pedestrian ? 0.0 : std::clamp(m.accel_mps2, -o.max_decel_mps2, o.max_accel_mps2);
    const SpeedProfile prof(v, a0, s_goal, T);
    TrajectoryMode mode;
    mode.probability = w[i] / sum;
    mode.steps.reserve(o.future_steps);
    Eigen::Vector2d last = frame.ToGlobal(Eigen::Vector2d::Zero());
    double dir_c = frame.cos_yaw(), dir_s = frame.sin_yaw();
    for (int k = 1; k <= o.future_steps; ++k) {
      const double t = k * o.step_s;
      const Station st = SampleAt(p, std::clamp(prof.At(t), 0.0, s_goal));
      const Eigen::Vector2d pg = frame.ToGlobal(st.p);
      // The direction of motion (kept while standing still) orients the scale.
      const Eigen::Vector2d d = pg - last;
      const double dn = d.norm();
      if (dn > 1e-3) dir_c = d.x() / dn, dir_s = d.y() / dn;
      last = pg;
      // Per-step scale in the path's own axes, then into the global axes.
      const double b_long = o.output_b0_m + o.output_b_growth_mps * t;
      const double b_lat = o.output_b0_m + 0.5 * o.output_b_growth_mps * t +
                           LaplaceScaleOfSigma(std::sqrt(std::max(0.0, st.map_var_lat)));
      const Cov2 cg = Cov2::FromLaplaceScales(b_long, b_lat).RotatedCS(dir_c, dir_s);
      TrajectoryStep step;
      step.x = pg.x();
      step.y = pg.y();
      step.b_x = LaplaceScaleOfSigma(cg.SigmaX());
      step.b_y = LaplaceScaleOfSigma(cg.SigmaY());
      mode.steps.push_back(step);
    }
    pred.modes.push_back(std::move(mode));
  }
  if (!FinitePrediction(pred)) return PredictConstantVelocity(track, o);
  return pred;
}

PredictionSet GoalPredictor::PredictAll(const std::vector<AgentTrack>& tracks,
                                        const MapContext* map, int64_t stamp_ns) const {
  static const MapContext kNoMap;
  PredictionSet set;
  set.stamp_ns = stamp_ns;
  set.tracks_stamp_ns = stamp_ns;
  set.map_stamp_ns = map ? map->stamp_ns() : 0;
  set.step_s = options_.step_s;
  set.agents.reserve(tracks.size());
  for (const AgentTrack& t : tracks) set.agents.push_back(Predict(t, map ? *map : kNoMap));
  return set;
}

AgentPrediction PredictConstantVelocity(const AgentTrack& track, const PredictorOptions& o) {
  AgentPrediction pred;
  pred.agent_id = track.id;
  pred.cls = track.cls;
  if (track.history.empty()) return pred;
  const HistoryStep& h = track.history.back();
  TrajectoryMode mode;
  mode.probability = 1.0;
  for (int k = 1; k <= o.future_steps; ++k) {
    const double t = k * o.step_s;
    TrajectoryStep s;
    s.x = h.x + h.vx * t;
    s.y = h.y + h.vy * t;
    s.b_x = s.b_y = o.output_b0_m + o.output_b_growth_mps * t;
    mode.steps.push_back(s);
  }
  pred.modes.push_back(std::move(mode));
  return pred;
}

}  // namespace mapunc::prediction
