#include "mapping/line_suppression.hpp"

#include <algorithm>
#include <numeric>

namespace mapunc::mapping {
namespace {

double DistanceToPolyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& l) {
  double best = 1e18;
  for (size_t i = 1; i < l.size(); ++i) {
    const Eigen::Vector2d ab = l[i] - l[i - 1];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - l[i - 1]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (l[i - 1] + t * ab - p).squaredNorm());
  }
  if (l.size() == 1) best = (p - l[0]).squaredNorm();
  return std::sqrt(best);
}

}  // namespace

std::vector<RawElement> SuppressDuplicateLines(std::vector<RawElement> lines, MapClass cls,
                                               double distance_m, double max_shared) {
  std::vector<size_t> order(lines.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return lines[a].quality > lines[b].quality; });
  std::vector<char> keep(lines.size(), 1);
  std::vector<size_t> kept;
  for (size_t i : order) {
    const RawElement& e = lines[i];
    if (e.cls != cls || e.closed || e.line.size() < 2) continue;
    const int n = std::max(2, static_cast<int>(PolylineLength(e.line, false)) + 1);
    const std::vector<Eigen::Vector2d> samples = ResampleEvenly(e.line, false, n);
    int shared = 0;
    for (const auto& p : samples)
      for (size_t j : kept)
        if (DistanceToPolyline(p, lines[j].line) <= distance_m) {
          ++shared;
          break;
        }
    if (shared > max_shared * n) {
      keep[i] = 0;
      continue;
    }
    kept.push_back(i);
  }
  std::vector<RawElement> out;
  for (size_t i = 0; i < lines.size(); ++i)
    if (keep[i]) out.push_back(std::move(lines[i]));
  return out;
}

}  // namespace mapunc::mapping
