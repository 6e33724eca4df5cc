// Polyline helpers used by extraction and vectorization.
#include <algorithm>
#include <cmath>

#include "mapping/element_extraction.hpp"

namespace mapunc::mapping {

void ReverseElement(RawElement* e) {
  std::reverse(e->line.begin(), e->line.end());
  std::reverse(e->gap_m.begin(), e->gap_m.end());
  std::swap(e->start, e->end);
  std::swap(e->extrap_start_m, e->extrap_end_m);
}

void SplitWhereMarked(const RawElement& e, const std::vector<char>& drop, EndKind cut_end,
                      double min_length_m, std::vector<RawElement>* out) {
  const size_t n = e.line.size();
  for (size_t i = 0; i < n;) {
    if (drop[i]) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < n && !drop[j]) ++j;
    RawElement part = e;
    part.line.assign(e.line.begin() + i, e.line.begin() + j);
    part.gap_m.assign(e.gap_m.begin() + i, e.gap_m.begin() + j);
    if (i > 0) part.start = cut_end, part.extrap_start_m = 0.0;
    if (j < n) part.end = cut_end, part.extrap_end_m = 0.0;
    if (part.line.size() >= 2 && PolylineLength(part.line, false) >= min_length_m)
      out->push_back(std::move(part));
    i = j;
  }
}

std::vector<Eigen::Vector2d> ResampleEvenly(const std::vector<Eigen::Vector2d>& line, bool closed,
                                            int n, std::vector<double>* arc_of_point) {
  std::vector<Eigen::Vector2d> pts = line;
  if (closed && !pts.empty()) pts.push_back(pts.front());
  std::vector<double> cum(pts.size(), 0.0);
  for (size_t i = 1; i < pts.size(); ++i) cum[i] = cum[i - 1] + (pts[i] - pts[i - 1]).norm();
  if (arc_of_point) *arc_of_point = cum;
  std::vector<Eigen::Vector2d> out;
  if (pts.empty() || n <= 0) return out;
  const double total = cum.back();
  if (total <= 0.0) return std::vector<Eigen::Vector2d>(n, pts.front());
  out.reserve(n);
  // Open: both ends included (step total / (n - 1)); closed: n distinct points
  // (step perimeter / n), as the ground truth is sampled.
  const double step = closed ? total / n : total / std::max(1, n - 1);
  size_t seg = 1;
  for (int k = 0; k < n; ++k) {
    const double s = std::min(total, k * step);
    while (seg + 1 < pts.size() && cum[seg] < s) ++seg;
    const double l = cum[seg] - cum[seg - 1];
    const double t = l > 0 ? (s - cum[seg - 1]) / l : 0.0;
    out.push_back(pts[seg - 1] + t * (pts[seg] - pts[seg - 1]));
  }
  return out;
}

}  // namespace mapunc::mapping
