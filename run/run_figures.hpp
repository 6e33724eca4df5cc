// Figures of a run, in the style of the paper's: per selected frame a BEV
// image of the ground truth beside the online map with 1-sigma ellipses; the
// predicted modes (probability as line width) against the true future; the
// frame where map uncertainty changed a prediction most, with and without it;
// and a short MJPG animation of the drive (cv::VideoWriter).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/agent_types.hpp"
#include "common/map_types.hpp"

namespace mapunc::run {

struct FigureInputs {
  std::string dataroot, version, out_dir;
  std::vector<VectorMap> maps;                                 // as recorded (ego frame)
  std::vector<PredictionSet> predictions;                      // live, with map uncertainty
  std::vector<PredictionSet> predictions_without_uncertainty;  // the ablation (may be empty)
  /// The ablation's "with" rerun: compared with the "without" one, so the two
  /// differ only in the switch. Empty: `predictions` is used.
  std::vector<PredictionSet> predictions_with_uncertainty;
  int max_animation_frames = 400;
  double animation_fps = 10.0;
};

/// Draws into out_dir (created); returns {"<figure>": "<path>", ...}. Throws
/// std::runtime_error when the drive cannot be read.
nlohmann::json DrawRunFigures(const FigureInputs& inputs);

}  // namespace mapunc::run
