// The map in an agent's frame: origin at the agent, x along its heading.
//
// A vertex of a map published in the ego frame of pose E (global yaw psi_E)
// is moved into the frame of agent A (global yaw psi_A) by
//   p_A = R(-psi_A) (E.ToParent(p_E) - A.position),
// and its covariance by the rotation R(psi_E - psi_A):
//   Sigma_A = R(psi_E - psi_A) diag(2 b_x^2, 2 b_y^2) R(psi_E - psi_A)^T.
// sigma' is the square root of the diagonal of Sigma_A. (Rotating b by the
// global->agent angle alone, or leaving it in the mapper's axes, is the frame
// mismatch the method notes describe; this is the composed rotation.)
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/geometry.hpp"
#include "common/map_types.hpp"
#include "prediction/spread_transform.hpp"

namespace mapunc::prediction {

/// A vertex in the agent frame: location, full covariance and sigma'.
struct AgentFrameVertex {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Cov2 cov;
  Eigen::Vector2d sigma = Eigen::Vector2d::Zero();  // sigma' (diagonal of cov, square-rooted)
};

struct AgentFrameElement {
  uint32_t id = 0;
  MapClass label = MapClass::kDivider;
  std::vector<AgentFrameVertex> vertices;
};

/// A rigid frame change global <-> agent with the matching covariance rotation.
class AgentFrame {
 public:
  explicit AgentFrame(const Pose2& agent_in_global)
      : pose_(agent_in_global),
        c_(std::cos(agent_in_global.yaw)),
        s_(std::sin(agent_in_global.yaw)) {}
  Eigen::Vector2d ToAgent(const Eigen::Vector2d& g) const {
    const double dx = g.x() - pose_.x, dy = g.y() - pose_.y;
    return {c_ * dx + s_ * dy, -s_ * dx + c_ * dy};
  }
  Eigen::Vector2d ToGlobal(const Eigen::Vector2d& a) const {
    return {pose_.x + c_ * a.x() - s_ * a.y(), pose_.y + s_ * a.x() + c_ * a.y()};
  }
  /// A global-frame covariance expressed in the agent frame.
  Cov2 CovToAgent(const Cov2& global) const { return global.RotatedCS(c_, -s_); }
  Cov2 CovToGlobal(const Cov2& agent) const { return agent.RotatedCS(c_, s_); }
  double cos_yaw() const { return c_; }
  double sin_yaw() const { return s_; }
  const Pose2& pose() const { return pose_; }

 private:
  Pose2 pose_;
  double c_, s_;
};

/// Every vertex of `map` (ego frame of map.ego_pose) in the frame of the agent
/// at `agent_in_global`, with sigma'. `use_uncertainty` false zeroes b.
std::vector<AgentFrameElement> MapInAgentFrame(const VectorMap& map, const Pose2& agent_in_global,
                                               bool use_uncertainty);

}  // namespace mapunc::prediction
