#include "prediction/agent_frame.hpp"

namespace mapunc::prediction {

std::vector<AgentFrameElement> MapInAgentFrame(const VectorMap& map, const Pose2& agent_in_global,
                                               bool use_uncertainty) {
  // Composed: mapper-ego frame -> agent frame is ego.Compose-inverse; its angle is
  // psi_E - psi_A.
  const Pose2 ego_in_agent = agent_in_global.Inverse().Compose(map.ego_pose);
  const double theta = ego_in_agent.yaw;
  std::vector<AgentFrameElement> out;
  out.reserve(map.elements.size());
  for (const MapElement& e : map.elements) {
    AgentFrameElement a;
    a.id = e.id;
    a.label = e.Label();
    a.vertices.reserve(e.vertices.size());
    for (const MapVertex& v : e.vertices) {
      AgentFrameVertex av;
      av.p = ego_in_agent.ToParent({v.x, v.y});
      if (use_uncertainty) av.cov = Cov2::FromLaplaceScales(v.b_x, v.b_y).Rotated(theta);
      av.sigma = {av.cov.SigmaX(), av.cov.SigmaY()};
      a.vertices.push_back(av);
    }
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace mapunc::prediction
