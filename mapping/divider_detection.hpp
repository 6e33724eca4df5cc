// Lane dividers: thin marking pieces joined along their direction (dashes)
// into chains, each fitted by an ordered polyline; and the road-piece cuts
// their dash patterns and bends show.
#pragma once

#include <algorithm>
#include <vector>

#include "mapping/bev_grid.hpp"
#include "mapping/element_extraction.hpp"
#include "mapping/marking_pieces.hpp"

namespace mapunc::mapping {

/// The SNR term of a divider's quality: min(1, snr / 8), full from SNR 8 up.
inline double DividerSnrTerm(double snr) { return std::min(1.0, snr / 8.0); }

/// Which pieces are paint: brighter than the ground on both sides (SideContrast, times the
/// mean illumination `gain` along the piece when there is one) by at least `min_side`.
struct PaintTest {
  cv::Mat gain;  // CV_32F, or empty
  double min_side = 0.0;
};

/// Dividers among the pieces not in a crossing; `piece_cuts` receives the
/// road-piece cuts found on them (dash irregularities, straight/bend breaks).
/// `gray` (unseen cells filled) gives each line its side contrast. With `paint`, a
/// chain joins paint only to paint and the other pieces (kerb stones, the edges of
/// shadows and smears) only to each other: a lane line does not go on as a kerb.
std::vector<RawElement> FindDividers(const std::vector<Piece>& pieces, const cv::Mat& gray,
                                     const cv::Mat& observed, const BevGrid& grid,
                                     const ExtractionOptions& o, double noise,
                                     std::vector<RoadCut>* piece_cuts,
                                     const PaintTest* paint = nullptr);

}  // namespace mapunc::mapping
