#include "mapping/corner_joining.hpp"

#include <cmath>

#include "mapping/boundary_detection.hpp"
#include "mapping/line_extension.hpp"

namespace mapunc::mapping {
namespace {

constexpr double kTangentM = 4.0;  // end directions: the chord over the last 4 m

struct Candidate {
  size_t i = 0, j = 0;
  bool flip_i = false, flip_j = false;  // orient i to end at the corner, j to start there
  Eigen::Vector2d corner;
  double cost = 1e18;
};

// With a ending and b starting at the corner: where the two end lines cross.
bool CornerOf(const RawElement& a, const RawElement& b, const CornerOptions& o,
              Eigen::Vector2d* corner, double* cost) {
  if (a.end != EndKind::kEvidence || b.start != EndKind::kEvidence) return false;
  if (PolylineLength(a.line, false) < o.min_leg_m || PolylineLength(b.line, false) < o.min_leg_m)
    return false;
  const Eigen::Vector2d da = OutwardDirection(a.line, true, kTangentM);
  const Eigen::Vector2d db = OutwardDirection(b.line, false, kTangentM);
  if (da.isZero() || db.isZero()) return false;
  // Turn from a's direction of travel into b's (b travels away from the corner: -db).
  const double turn = std::acos(std::clamp(da.dot(-db), -1.0, 1.0));
  if (turn < o.min_angle_rad || turn > o.max_angle_rad) return false;
  // a.back() + s da = b.front() + t db.
  const Eigen::Vector2d pa = a.line.back(), pb = b.line.front(), w = pb - pa;
  const double den = da.x() * (-db.y()) - da.y() * (-db.x());
  if (std::abs(den) < 1e-9) return false;
  const double s = (w.x() * (-db.y()) - w.y() * (-db.x())) / den;
  const double t = (da.x() * w.y() - da.y() * w.x()) / den;
  // Slightly behind an end is fine (the outline is cut a little past the turn).
  if (s < -1.0 || t < -1.0 || s > o.max_gap_m || t > o.max_gap_m) return false;
  *corner = pa + s * da;
  *cost = std::abs(s) + std::abs(t);
  return true;
}

}  // namespace

std::vector<RawElement> JoinCorners(std::vector<RawElement> lines, const CornerOptions& o) {
  for (;;) {
    Candidate best;
    for (size_t i = 0; i < lines.size(); ++i) {
      for (size_t j = 0; j < lines.size(); ++j) {
        if (i == j || lines[i].closed || lines[j].closed) continue;
        for (int flip = 0; flip < 4; ++flip) {
          RawElement a = lines[i], b = lines[j];
          if (flip & 1) ReverseElement(&a);
          if (flip & 2) ReverseElement(&b);
          Eigen::Vector2d corner;
          double cost = 0.0;
          if (CornerOf(a, b, o, &corner, &cost) && cost < best.cost)
            best = {i, j, (flip & 1) != 0, (flip & 2) != 0, corner, cost};
        }
      }
    }
    if (best.cost >= 1e17) return lines;
    RawElement a = lines[best.i], b = lines[best.j];
    if (best.flip_i) ReverseElement(&a);
    if (best.flip_j) ReverseElement(&b);
    // Drop the points of either leg that lie past the corner, then meet there.
    auto past = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& out_dir) {
      return (p - best.corner).dot(out_dir) > 0.0;
    };
    const Eigen::Vector2d da = OutwardDirection(a.line, true, kTangentM);
    while (a.line.size() > 2 && past(a.line.back(), da)) a.line.pop_back(), a.gap_m.pop_back();
    const Eigen::Vector2d db = OutwardDirection(b.line, false, kTangentM);
    size_t drop = 0;
    while (b.line.size() - drop > 2 && past(b.line[drop], db)) ++drop;
    RawElement m = a;
    auto bridge = [&](const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
      const double d = (to - from).norm();
      for (double s = 0.5; s < d; s += 0.5) {
        m.line.push_back(from + (to - from) * (s / d));
        m.gap_m.push_back(std::min(s, d - s));
      }
    };
    bridge(a.line.back(), best.corner);
    m.line.push_back(best.corner);
    m.gap_m.push_back((best.corner - a.line.back()).norm());
    bridge(best.corner, b.line[drop]);
    m.line.insert(m.line.end(), b.line.begin() + static_cast<long>(drop), b.line.end());
    m.gap_m.insert(m.gap_m.end(), b.gap_m.begin() + static_cast<long>(drop), b.gap_m.end());
    m.end = b.end;
    m.extrap_end_m = b.extrap_end_m;
    JoinEvidence(a, b, &m);
    const size_t hi = std::max(best.i, best.j), lo = std::min(best.i, best.j);
    lines.erase(lines.begin() + static_cast<long>(hi));
    lines.erase(lines.begin() + static_cast<long>(lo));
    lines.push_back(std::move(m));
  }
}

}  // namespace mapunc::mapping
