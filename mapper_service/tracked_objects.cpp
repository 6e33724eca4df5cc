#include "mapper_service/tracked_objects.hpp"

#include <cmath>

namespace mapunc::mapper_service {

std::vector<AgentState> TracksAt(const TrackedObjects& tracks, int64_t stamp_ns,
                                 double max_age_ms) {
  const double dt_s = 1e-9 * static_cast<double>(stamp_ns - tracks.stamp_ns);
  if (tracks.stamp_ns == 0 || std::abs(dt_s) * 1e3 > max_age_ms) return {};
  std::vector<AgentState> out = tracks.agents;
  for (AgentState& a : out) a.x_m += a.vx_mps * dt_s, a.y_m += a.vy_mps * dt_s;
  return out;
}

}  // namespace mapunc::mapper_service
