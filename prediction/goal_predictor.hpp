// The goal-based predictor (in the spirit of DenseTNT, without learning):
// dense goal candidates along every candidate path (lanes reachable within the
// horizon, kinematic arcs, pedestrian walks), each scored by
//   path prior + lane match under the map's uncertainty
//   + kinematic plausibility of the speed profile it needs
//   + road_weight * log P(path to it inside the road | boundary Laplace spread),
// six diverse goals chosen by non-maximum suppression, a smooth speed profile
// to each, softmax probabilities, and a per-step Laplace scale growing with
// time and with the lane's uncertainty.
//
// Agents are predicted independently, so the order of agents never matters.
#pragma once

#include <cstdint>
#include <vector>

#include "common/agent_types.hpp"
#include "prediction/agent_history.hpp"
#include "prediction/ego_agent.hpp"
#include "prediction/map_context.hpp"
#include "prediction/predictor_options.hpp"

namespace mapunc::prediction {

/// What a prediction was made of (diagnostics and tests): the candidate paths and,
/// per output mode, the goal it came from.
struct PredictionDebug {
  struct ChosenGoal {
    int path = 0;  // index into kinds / base_scores
    double s = 0.0;
    double score = 0.0;
    double log_road = 0.0;
    bool off_road = false;
  };
  std::vector<int> kinds;  // PathKind of every candidate path, as int
  std::vector<double> base_scores;
  std::vector<ChosenGoal> chosen;
};

class GoalPredictor {
 public:
  explicit GoalPredictor(const PredictorOptions& options) : options_(options) {}

  /// Predicts one agent; `map` may be empty (no map: kinematic candidates only).
  AgentPrediction Predict(const AgentTrack& track, const MapContext& map,
                          PredictionDebug* debug = nullptr) const;

  /// Predicts every track at `stamp_ns`; a null map means the kinematic fallback.
  PredictionSet PredictAll(const std::vector<AgentTrack>& tracks, const MapContext* map,
                           int64_t stamp_ns) const;

  const PredictorOptions& options() const { return options_; }

 private:
  PredictorOptions options_;
};

/// The constant-velocity baseline: one mode, straight at the current velocity.
AgentPrediction PredictConstantVelocity(const AgentTrack& track, const PredictorOptions& options);

}  // namespace mapunc::prediction
