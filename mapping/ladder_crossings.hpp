// Ladder crossings: two rails painted across the road, joined by thin rungs
// (Boston's crossings, scene-0523's; the generator's `--ladder-crossings`).
// Rails and rungs touch, so the marking evidence holds the whole ladder as
// one connected piece: too wide for a zebra's stripe and not a line, it used
// to be lost (no crossing) or read as two dividers across the road.
#pragma once

#include <vector>

#include "mapping/bev_grid.hpp"
#include "mapping/element_extraction.hpp"
#include "mapping/marking_pieces.hpp"

namespace mapunc::mapping {

/// What a piece of marking evidence shows as a ladder, in the frame of its
/// rails: `along` runs along them (across the road), `across` from one rail to
/// the other.
struct LadderFit {
  bool found = false;
  int rungs = 0;
  Eigen::Vector2d along{1, 0}, across{0, 1};
  double s_lo = 0, s_hi = 0;  // extent along the rails about the piece's centre (m)
  double t_lo = 0, t_hi = 0;  // the rails' outer edges about the piece's centre (m)
  double spread_m = 0;        // mean deviation of the rails' cells from straight edges
};

/// Fits a ladder to `piece`: two straight rails `min_gap_m`..`max_gap_m` apart
/// (outer edges), each present along most of the piece, with at least
/// `min_rungs` rungs between them, no wider than a metre, at a pitch of at
/// most `max_pitch_m`, that leave most of the ground between the rails bare.
LadderFit FitLadder(const Piece& piece, double cell_m, int min_rungs, double max_pitch_m,
                    double min_gap_m = 1.5, double max_gap_m = 5.0);

/// The ladders among `pieces` (those not already in a crossing) as closed
/// crossing polygons; their pieces are marked `in_crossing`. `noise` is the
/// top-hat's robust noise level (for the SNR).
std::vector<RawElement> FindLadderCrossings(std::vector<Piece>& pieces, const BevGrid& grid,
                                            const ExtractionOptions& o, double noise);

}  // namespace mapunc::mapping
