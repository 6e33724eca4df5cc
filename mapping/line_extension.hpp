// Continuing an open line straight to the range edge. The ground truth is
// clipped at the range edge, so a line whose evidence stops a few metres short
// of it (beyond the finest camera's useful range, behind a parked car) scores
// far better continued than cut short; the continued part is marked
// extrapolated, so the b model gives it the along-line spread of missing
// evidence.
#pragma once

#include "mapping/bev_grid.hpp"
#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {

/// Unit direction out of the line at its end (at_end) or its start: the chord
/// over its last `tangent_m` (zero for a degenerate line).
Eigen::Vector2d OutwardDirection(const std::vector<Eigen::Vector2d>& l, bool at_end,
                                 double tangent_m);

/// Distance from p along the unit direction d to the edge of the grid's range
/// (0 if p lies outside it).
double DistanceToEdge(const Eigen::Vector2d& p, const Eigen::Vector2d& d, const BevGrid& g);

/// Continues `e` straight from its end (at_end) or start along the unit
/// direction d for length_m, with points every 0.5 m. The added part has no
/// evidence: its gap grows along it and it counts as extrapolated.
void ContinueStraight(RawElement* e, bool at_end, const Eigen::Vector2d& d, double length_m);

/// Extends each end of `e` that stopped on evidence (EndKind::kEvidence) along
/// its end direction (chord over the last `tangent_m`) when the range edge is
/// at most `max_m` away in that direction. Closed elements are left alone.
void ExtendEndsToEdge(RawElement* e, const BevGrid& grid, double max_m, double tangent_m = 4.0);

/// The ground truth's boundaries end `inset_m` inside the range edge (the
/// MapTR convention: the road outline is cut with the range shrunk by 0.2 m, so
/// the range's own edges are not boundaries). Each end of `e` at the range edge
/// (EndKind::kRangeEdge or kExtended) is moved there: trimmed where it lies
/// beyond, continued straight where it stops short.
void EndAtRangeInset(RawElement* e, const BevGrid& grid, double inset_m);

}  // namespace mapunc::mapping
