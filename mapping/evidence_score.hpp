// The score of an element says how much of it the cameras saw, not only how
// strong the evidence was where they did: a line continued 40 m from 10 m of
// paint, or bridged across a long hole, is a guess along most of its length.
// The extraction's quality (length and contrast of the evidence, two-sided
// paint, confirmation over frames later) is scaled by the seen fraction, and
// short open elements score less (short paint is often no lane line).
#pragma once

#include "mapping/element_extraction.hpp"
#include "mapping/mapper_options.hpp"

namespace mapunc::mapping {

/// Share of an open element's length that evidence supports: not
/// extrapolated, and within `seen_gap_m` of evidence where interpolated (the
/// middle of a dash gap is no hole). Closed elements (crossings): 1 minus the
/// share of their long extent grown to the kerbs beyond the usual gap.
double SeenFraction(const RawElement& element, double seen_gap_m, double grown_free_m);

/// The element's score in [0, 1]: quality x seen fraction ^ seen_exponent,
/// x min(1, length / full_length_m) for open elements.
double EvidenceScore(const RawElement& element, const ScoreOptions& options, double grown_free_m);

}  // namespace mapunc::mapping
