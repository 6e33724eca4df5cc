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

/// Dividers among the pieces not in a crossing; `piece_cuts` receives the
/// road-piece cuts found on them (dash irregularities, straight/bend breaks).
/// `gray` (unseen cells filled) gives each line its side contrast.
std::vector<RawElement> FindDividers(const std::vector<Piece>& pieces, const cv::Mat& gray,
                                     const cv::Mat& observed, const BevGrid& grid,
                                     const ExtractionOptions& o, double noise,
                                     std::vector<RoadCut>* piece_cuts);

}  // namespace mapunc::mapping
