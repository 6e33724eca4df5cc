#include "metrics/prediction_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace mapunc::metrics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json SummaryJson(const DisplacementSummary& s) {
  return {{"minADE", Num(s.min_ade)},
          {"minFDE", Num(s.min_fde)},
          {"MR", Num(s.miss_rate)},
          {"count", s.count}};
}

// Index of the sample whose stamp is within tolerance of t, or -1.
int FindStamp(const std::vector<TimedPosition>& series, int64_t t, int64_t tolerance_ns) {
  auto it = std::lower_bound(series.begin(), series.end(), t - tolerance_ns,
                             [](const TimedPosition& p, int64_t v) { return p.stamp_ns < v; });
  if (it == series.end() || it->stamp_ns > t + tolerance_ns) return -1;
  return static_cast<int>(it - series.begin());
}

}  // namespace

std::optional<TrajectoryScore> ScoreTrajectory(const std::vector<TrajectoryMode>& modes,
                                               const std::vector<Eigen::Vector2d>& truth,
                                               double miss_threshold_m, int max_modes) {
  if (truth.empty()) return std::nullopt;
  const size_t horizon = truth.size();
  std::vector<size_t> considered(modes.size());
  for (size_t m = 0; m < modes.size(); ++m) considered[m] = m;
  if (max_modes >= 0 && considered.size() > static_cast<size_t>(max_modes)) {
    std::stable_sort(considered.begin(), considered.end(), [&](size_t a, size_t b) {
      return modes[a].probability > modes[b].probability;
    });
    considered.resize(max_modes);
  }
  std::optional<TrajectoryScore> best;
  for (size_t m : considered) {
    const auto& steps = modes[m].steps;
    if (steps.size() < horizon) continue;
    double sum = 0.0;
    bool finite = true;
    for (size_t k = 0; k < horizon; ++k) {
      const double e = std::hypot(steps[k].x - truth[k].x(), steps[k].y - truth[k].y());
      if (!std::isfinite(e)) finite = false;
      sum += e;
    }
    if (!finite) continue;
    const double fde = std::hypot(steps[horizon - 1].x - truth.back().x(),
                                  steps[horizon - 1].y - truth.back().y());
    if (!best || fde < best->min_fde) {
      best = TrajectoryScore{static_cast<int>(m), sum / horizon, fde, false};
    }
  }
  if (best) best->miss = best->min_fde > miss_threshold_m;
  return best;
}

std::optional<std::vector<Eigen::Vector2d>> FutureWithFullHistory(
    const std::vector<TimedPosition>& series, int64_t t0_ns, int64_t step_ns, int history_steps,
    int future_steps, int64_t tolerance_ns) {
  for (int k = 0; k < history_steps; ++k)
    if (FindStamp(series, t0_ns - k * step_ns, tolerance_ns) < 0) return std::nullopt;
  std::vector<Eigen::Vector2d> future;
  future.reserve(future_steps);
  for (int k = 1; k <= future_steps; ++k) {
    const int i = FindStamp(series, t0_ns + k * step_ns, tolerance_ns);
    if (i < 0) return std::nullopt;
    future.push_back(series[i].position);
  }
  return future;
}

void PredictionScorer::Sums::Add(const TrajectoryScore& s) {
  ++count;
  ade += s.min_ade;
  fde += s.min_fde;
  misses += s.miss ? 1 : 0;
}

DisplacementSummary PredictionScorer::Sums::Summary() const {
  if (count == 0) return {0, kNaN, kNaN, kNaN};
  const double n = static_cast<double>(count);
  return {count, ade / n, fde / n, misses / n};
}

bool PredictionScorer::Add(const AgentPrediction& prediction,
                           const std::vector<Eigen::Vector2d>& truth, bool is_ego) {
  const auto score = ScoreTrajectory(prediction.modes, truth, miss_threshold_m_);
  if (!score) {
    ++unscorable_;
    return false;
  }
  AddScore(*score, prediction.cls, is_ego);
  return true;
}

void PredictionScorer::AddScore(const TrajectoryScore& score, AgentClass cls, bool is_ego) {
  if (is_ego) {
    ego_.Add(score);
    return;
  }
  overall_.Add(score);
  by_class_[static_cast<int>(cls)].Add(score);
}

PredictionReport PredictionScorer::Report() const {
  PredictionReport r;
  r.overall = overall_.Summary();
  for (int c = 0; c < kNumAgentClasses; ++c) r.by_class[c] = by_class_[c].Summary();
  r.ego = ego_.Summary();
  r.unscorable = unscorable_;
  return r;
}

nlohmann::json ToJson(const PredictionReport& r) {
  nlohmann::json j = SummaryJson(r.overall);
  nlohmann::json by_class = nlohmann::json::object();
  for (int c = 0; c < kNumAgentClasses; ++c)
    if (r.by_class[c].count > 0) by_class[kAgentClassNames[c]] = SummaryJson(r.by_class[c]);
  j["by_class"] = by_class;
  j["ego"] = SummaryJson(r.ego);
  j["unscorable"] = r.unscorable;
  j["convention"] = "HiVT: best mode by final displacement; miss if its FDE > 2.0 m";
  return j;
}

std::string FormatTable(const PredictionReport& r) {
  std::ostringstream os;
  char line[160];
  auto row = [&](const char* name, const DisplacementSummary& s) {
    std::snprintf(line, sizeof(line), "  %-12s %8.3f %8.3f %7.3f %8lld\n", name, s.min_ade,
                  s.min_fde, s.miss_rate, static_cast<long long>(s.count));
    os << line;
  };
  os << "Prediction (6 modes, HiVT convention: best mode by FDE, miss > 2.0 m)\n";
  std::snprintf(line, sizeof(line), "  %-12s %8s %8s %7s %8s\n", "agents", "minADE", "minFDE", "MR",
                "count");
  os << line;
  row("all tracked", r.overall);
  for (int c = 0; c < kNumAgentClasses; ++c)
    if (r.by_class[c].count > 0) row(kAgentClassNames[c], r.by_class[c]);
  row("ego", r.ego);
  if (r.unscorable > 0) os << "  unscorable predictions (no usable mode): " << r.unscorable << "\n";
  return os.str();
}

}  // namespace mapunc::metrics
