// What every candidate path shares (internal to the path builders): the horizon, the
// station spacing and the geometry recomputed from the station points.
#pragma once

#include <algorithm>
#include <cmath>

#include "prediction/candidate_paths.hpp"

namespace mapunc::prediction {

constexpr int kMaxStations = 40;  // per path: the goal spacing grows with the reach beyond this

inline double HorizonS(const PredictorOptions& o) { return o.future_steps * o.step_s; }

inline double StationSpacing(const Reach& r, const PredictorOptions& o) {
  // At most 2 m, so a boundary crossed by a step is always found near one of its ends.
  return std::min(std::max(o.goal_spacing_m, r.s_hi / kMaxStations), 2.0);
}

/// Recomputes headings and curvature from the station points.
inline void FinishGeometry(CandidatePath* path, double spacing) {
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

}  // namespace mapunc::prediction
