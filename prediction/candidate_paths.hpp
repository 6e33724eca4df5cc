// Candidate paths of one agent, in its frame (origin at the agent, x along its
// heading), sampled at fixed arc-length stations. A path is either a lane
// sequence reachable within the horizon (lane geometry fused with the
// kinematic extrapolation, weighted by the map's lateral uncertainty;
// prediction/lane_paths.cpp), or a kinematic arc (constant curvature), or, for
// pedestrians, a straight walk, or staying put. Every station of every path is a
// goal candidate; the road term along a path is prediction/road_score.cpp.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "prediction/agent_frame.hpp"
#include "prediction/map_context.hpp"
#include "prediction/motion_state.hpp"
#include "prediction/predictor_options.hpp"

namespace mapunc::prediction {

struct Station {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  // agent frame
  double heading = 0.0;                         // agent frame
  double s = 0.0;                               // arc length from the agent
  double map_var_lat = 0.0;  // lateral variance of the lane under this station (m^2)
  double log_road = 0.0;     // log P(path up to here inside the road), running minimum
  double kappa_max = 0.0;    // largest |curvature| up to here
};

enum class PathKind { kLane, kKinematic, kWalk, kStationary };

struct CandidatePath {
  PathKind kind = PathKind::kKinematic;
  double base_score = 0.0;  // log prior of the path itself
  std::vector<Station> st;
};

/// Reach of the horizon: the arc-length range of plausible goals.
struct Reach {
  double s_lo = 0.0, s_hi = 0.0;
};
Reach ComputeReach(const MotionState& m, bool pedestrian, const PredictorOptions& o);

/// Lane paths reachable from the agent (empty without lanes nearby), each with its prior:
/// log(lane existence) + the match of the agent's recent poses to the lane (against the
/// kinematic hypothesis) + log of the branch probability.
void AddLanePaths(const MotionState& m, const AgentFrame& frame, const MapContext& map,
                  const Reach& reach, const PredictorOptions& o, std::vector<CandidatePath>* out);
/// Constant-curvature arcs around the observed yaw rate.
void AddKinematicPaths(const MotionState& m, const Reach& reach, const PredictorOptions& o,
                       std::vector<CandidatePath>* out);
/// Straight walks in a fan of headings (pedestrians).
void AddWalkPaths(const MotionState& m, const Reach& reach, const PredictorOptions& o,
                  std::vector<CandidatePath>* out);

/// One station at the agent: it stays where it is (scored by GoalPredictor).
void AddStationaryPath(std::vector<CandidatePath>* out);

/// Fills Station::log_road along the path from the boundaries of `map`.
void ScoreRoad(const AgentFrame& frame, const MapContext& map, const PredictorOptions& o,
               CandidatePath* path);

/// Interpolates a path at arc length s (beyond the end: along the last heading).
Station SampleAt(const CandidatePath& path, double s);

}  // namespace mapunc::prediction
