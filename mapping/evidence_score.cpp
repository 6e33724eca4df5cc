#include "mapping/evidence_score.hpp"

#include <algorithm>
#include <cmath>

#include "mapping/crossing_cuts.hpp"

namespace mapunc::mapping {

double SeenFraction(const RawElement& e, double seen_gap_m, double grown_free_m) {
  if (e.line.size() < 2) return 0.0;
  if (e.closed) {
    // A crossing's stripes span its width; what it was grown by to reach the
    // kerbs (beyond the usual half metre each side) is unseen.
    const CrossingAxes ax = AxesOf(e);
    const double extent = ax.hi - ax.lo;
    if (!(extent > 0.0)) return 1.0;
    return std::clamp(1.0 - std::max(0.0, e.grown_m - grown_free_m) / extent, 0.0, 1.0);
  }
  double total = 0.0, unseen = 0.0, s = 0.0;
  const double length = PolylineLength(e.line, false);
  const bool gaps = e.gap_m.size() == e.line.size();
  for (size_t i = 1; i < e.line.size(); ++i) {
    const double l = (e.line[i] - e.line[i - 1]).norm();
    const double mid = s + 0.5 * l;
    s += l;
    total += l;
    const bool extrapolated = mid < e.extrap_start_m || mid > length - e.extrap_end_m;
    const bool hole = gaps && 0.5 * (e.gap_m[i] + e.gap_m[i - 1]) > seen_gap_m;
    if (extrapolated || hole) unseen += l;
  }
  return total > 0.0 ? std::clamp(1.0 - unseen / total, 0.0, 1.0) : 0.0;
}

double EvidenceScore(const RawElement& e, const ScoreOptions& o, double grown_free_m) {
  double score = std::clamp(e.quality, 0.0, 1.0);
  if (o.seen_exponent > 0.0)
    score *= std::pow(SeenFraction(e, o.seen_gap_m, grown_free_m), o.seen_exponent);
  // Short paint is more often an arrow, a stop line or a fragment than a lane
  // line (calibration drive: 14 % of dividers under 5 m matched, 52 % at 10-15 m).
  if (o.full_length_m > 0.0 && !e.closed)
    score *= std::min(1.0, PolylineLength(e.line, false) / o.full_length_m);
  // A road edge found as the outline of the asphalt's brightness is as sure as
  // the step across it: a kerb to pavement or grass steps by twice the
  // region's threshold and more, a texture edge, a shadow's fringe or a faded
  // patch by about the threshold (generated drives: outlines under 1.5 x
  // match the ground truth 1-3 % of the time, 1.5-2 x 27-43 %, over 2 x 82-89 %).
  if (o.edge_step_full > 1.0 && e.edge_step > 0.0)
    score *= std::clamp((e.edge_step - 1.0) / (o.edge_step_full - 1.0), 0.0, 1.0);
  return score;
}

}  // namespace mapunc::mapping
