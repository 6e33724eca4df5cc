// Road-piece cuts from the dash pattern. The map's dividers are separate
// elements per road piece, and the dash pattern restarts at every piece: a
// dash longer or shorter than the others, or a shorter gap, marks the
// boundary. Each irregularity gives two hypotheses (the pattern may run
// either way along the line).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "mapping/bev_grid.hpp"
#include "mapping/element_extraction.hpp"
#include "mapping/marking_pieces.hpp"

namespace mapunc::mapping {

struct SplitCandidate {
  Eigen::Vector2d h1, h2;  // pattern running against / along the line's +x direction
  Eigen::Vector2d u;       // road direction there
  double lateral = 0.0;    // the line's offset (ego y) where it was found
};

// A regular dashed line (dash and gap lengths repeat) and its irregularities.
struct DashedLine {
  double lo = 0, hi = 0;  // extent along the ego x axis
  double lateral = 0;
  std::vector<SplitCandidate> candidates;
};

/// When the chain of pieces fitted as `line` is a regular dash pattern, fills
/// `out` (extent, lateral offset, the irregularities) and returns true.
bool DashSplits(const std::vector<const Piece*>& chain, const RawElement& line,
                const cv::Mat& observed, const BevGrid& grid, const DashPatternOptions& o,
                DashedLine* out);

// Chooses the cuts. Right-hand traffic: the ego drives along the road's
// reference direction, so lines beyond the solid centre line on its left
// have their pattern running against +x, the others along it. A cut is
// corroborated when it is seen on two lines or only one dashed line covers
// that place; the corroborated ones are taken first, so a lone finding nearby
// is merged into them.
std::vector<RoadCut> ChooseSplits(const std::vector<DashedLine>& lines, double centre_lateral);

// Cuts every divider roughly along a split's direction where it crosses the
// split's cross-section.
/// Lines at more than `max_angle_rad` to a cut's direction are not cut by it.
std::vector<RawElement> CutAtSplits(std::vector<RawElement> lines, const std::vector<RoadCut>& cuts,
                                    double max_angle_rad);

}  // namespace mapunc::mapping
