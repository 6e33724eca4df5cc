// Drawing of probabilistic vector maps and predicted trajectories onto a BevCanvas, in the
// paper's style: boundary green, divider yellow (drawn a darker amber to read on white),
// crossing blue, centerline grey; 1-sigma ellipses (sigma = sqrt(2) b per axis) at vertices,
// filled translucent under the lines and never smaller than 1.5 px, so every size shows.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "common/agent_types.hpp"
#include "common/geometry.hpp"
#include "common/map_types.hpp"
#include "viz/bev_canvas.hpp"

namespace mapunc::viz {

/// BGR colour of a map class.
cv::Scalar ClassColour(MapClass cls);

struct MapStyle {
  double line_width_px = 2.0;
  bool draw_ellipses = true;       // 1-sigma ellipse at every vertex (b > 0 only)
  bool draw_vertices = true;       // a dot at every vertex
  double min_confidence = 0.0;     // elements with score x class probability below are skipped
  bool fade_by_confidence = true;  // less confident elements drawn lighter
};

/// Draws elements given in the ego frame of the canvas; class = most probable class.
void DrawMap(BevCanvas& canvas, const std::vector<MapElement>& elements,
             const MapStyle& style = MapStyle());

/// Grey of the ground truth drawn under a prediction.
inline const cv::Scalar kTruthGrey{165, 165, 165};

/// The ground truth as thin grey lines (class ignored), drawn under a prediction so misses and
/// inventions show in one panel.
void DrawTruthLines(BevCanvas& canvas, const std::vector<MapElement>& truth,
                    const cv::Scalar& colour = kTruthGrey);

/// The ego vehicle as a box (nuScenes' ego is about 4.1 m x 1.7 m) with a heading tick.
void DrawEgo(BevCanvas& canvas, double length_m = 4.08, double width_m = 1.73,
             const cv::Scalar& colour = {60, 60, 60});

/// An agent box at a pose given in the ego frame.
void DrawAgentBox(BevCanvas& canvas, const Pose2& pose_ego, double length_m, double width_m,
                  const cv::Scalar& colour);

struct TrajectoryStyle {
  cv::Scalar colour{180, 40, 200};  // predicted modes (magenta)
  double max_width_px = 5.0;        // width of a mode with probability 1
  double min_width_px = 1.0;
  bool draw_step_scale = false;  // 1-sigma ellipses of the per-step Laplace scale
  // Each mode's probability written at its end (modes below min_labelled_probability are not).
  bool label_probabilities = false;
  double min_labelled_probability = 0.05;
};

/// Draws the modes of a prediction given in the global frame, seen from `ego_global` (the
/// canvas's frame): line width grows with the mode's probability, the most probable mode is
/// drawn last (on top) and its end marked.
void DrawPrediction(BevCanvas& canvas, const AgentPrediction& prediction, const Pose2& ego_global,
                    const TrajectoryStyle& style = TrajectoryStyle());

/// The true future (global frame) as a dashed dark line with a marker at its end.
void DrawTrueFuture(BevCanvas& canvas, const std::vector<Eigen::Vector2d>& future_global,
                    const Pose2& ego_global, const cv::Scalar& colour = {30, 30, 30});

/// Faint grid lines every `spacing_m` through the ego origin, so distances can be read.
void DrawGrid(BevCanvas& canvas, double spacing_m = 10.0,
              const cv::Scalar& colour = {235, 235, 235});

}  // namespace mapunc::viz
