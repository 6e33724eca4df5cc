// Multimodal trajectory prediction metrics, HiVT's convention: the best mode is the one with
// the smallest final displacement; minADE is that mode's mean L2 error over the horizon, minFDE
// its final error, and the agent is a miss when that final error exceeds 2.0 m.
// PredictionScorer accumulates (prediction, truth) pairs; the offline experiment and
// `mapunc eval prediction` both use it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/agent_types.hpp"

namespace mapunc::metrics {

struct TrajectoryScore {
  int best_mode = -1;
  double min_ade = 0.0;
  double min_fde = 0.0;
  bool miss = false;
};

/// Scores the modes against `truth` (truth[k] at t0 + (k + 1) step). Only the `max_modes` most
/// probable modes take part (K = 6 as in the paper; ties keep their order), so a predictor
/// cannot gain by emitting more. Modes shorter than the truth, or with non-finite points, are
/// ignored; std::nullopt when no mode is usable or the truth is empty. best_mode indexes `modes`.
std::optional<TrajectoryScore> ScoreTrajectory(const std::vector<TrajectoryMode>& modes,
                                               const std::vector<Eigen::Vector2d>& truth,
                                               double miss_threshold_m = 2.0, int max_modes = 6);

/// A position sampled on the 10 Hz grid of a drive.
struct TimedPosition {
  int64_t stamp_ns = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

/// The ground-truth future of a series (sorted by stamp) for a prediction made at t0: the
/// positions at t0 + k step for k = 1..future_steps, provided the series also holds every
/// state t0 - k step for k = 0..history_steps-1 (full history). Samples match a grid time
/// within `tolerance_ns`. std::nullopt when any state is missing.
std::optional<std::vector<Eigen::Vector2d>> FutureWithFullHistory(
    const std::vector<TimedPosition>& series, int64_t t0_ns, int64_t step_ns = 100000000,
    int history_steps = 20, int future_steps = 30, int64_t tolerance_ns = 10000000);

struct DisplacementSummary {
  int64_t count = 0;
  double min_ade = 0.0;  // NaN when count == 0
  double min_fde = 0.0;
  double miss_rate = 0.0;
};

struct PredictionReport {
  DisplacementSummary overall;  // tracked agents (the ego is reported apart)
  std::array<DisplacementSummary, kNumAgentClasses> by_class;
  DisplacementSummary ego;
  int64_t unscorable = 0;  // predictions with no usable mode
};

class PredictionScorer {
 public:
  explicit PredictionScorer(double miss_threshold_m = 2.0) : miss_threshold_m_(miss_threshold_m) {}

  /// Scores one agent's prediction against its ground-truth future; false if unscorable.
  bool Add(const AgentPrediction& prediction, const std::vector<Eigen::Vector2d>& truth,
           bool is_ego = false);
  /// Adds an already computed score.
  void AddScore(const TrajectoryScore& score, AgentClass cls, bool is_ego = false);

  PredictionReport Report() const;

 private:
  struct Sums {
    int64_t count = 0, misses = 0;
    double ade = 0.0, fde = 0.0;
    void Add(const TrajectoryScore& s);
    DisplacementSummary Summary() const;
  };
  double miss_threshold_m_;
  Sums overall_, ego_;
  std::array<Sums, kNumAgentClasses> by_class_{};
  int64_t unscorable_ = 0;
};

/// JSON contract of `mapunc eval prediction`: minADE, minFDE, MR, count, by_class.<class>.*,
/// ego.*.
nlohmann::json ToJson(const PredictionReport& report);
std::string FormatTable(const PredictionReport& report);

}  // namespace mapunc::metrics
