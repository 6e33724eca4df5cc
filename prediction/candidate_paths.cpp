#include "prediction/candidate_paths.hpp"

#include <algorithm>
#include <cmath>

#include "prediction/motion_state.hpp"
#include "prediction/path_stations.hpp"

namespace mapunc::prediction {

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

void AddKinematicPaths(const MotionState& m, const Reach& reach, const PredictorOptions& o,
                       std::vector<CandidatePath>* out) {
  const double spacing = StationSpacing(reach, o);
  const double v = std::max(m.speed_mps, 1.0);
  for (double dw : {-0.2, -0.1, 0.0, 0.1, 0.2}) {
    CandidatePath path;
    path.st.reserve(static_cast<size_t>(reach.s_hi / spacing) + 2);
    path.kind = PathKind::kKinematic;
    path.base_score = std::log(o.kinematic_prior) - std::abs(dw) / o.yaw_rate_scale_rps;
    const double kappa = (HorizonYawRate(m, o) + dw) / v;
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

void AddStationaryPath(std::vector<CandidatePath>* out) {
  CandidatePath path;
  path.kind = PathKind::kStationary;
  path.st.push_back(Station{});
  out->push_back(std::move(path));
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
