#include "mapping/crossing_cuts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/geometry.hpp"
#include "mapping/line_extension.hpp"

namespace mapunc::mapping {
namespace {

const double kAlongCos = std::cos(0.5);  // "along the long axis": within 0.5 rad

bool InsidePolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

// Distance along the ray from p in direction u to the nearest crossing of the polyline
// (infinity if none).
double RayHit(const Eigen::Vector2d& p, const Eigen::Vector2d& u,
              const std::vector<Eigen::Vector2d>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k + 1 < line.size(); ++k) {
    const Eigen::Vector2d a = line[k], s = line[k + 1] - a;
    const double den = u.x() * s.y() - u.y() * s.x();
    if (std::abs(den) < 1e-12) continue;
    const Eigen::Vector2d ap = a - p;
    const double t = (ap.x() * s.y() - ap.y() * s.x()) / den;
    const double w = (ap.x() * u.y() - ap.y() * u.x()) / den;
    if (t > 0.0 && w >= 0.0 && w <= 1.0) best = std::min(best, t);
  }
  return best;
}

}  // namespace

CrossingAxes AxesOf(const RawElement& crossing) {
  CrossingAxes a;
  const auto& l = crossing.line;
  if (l.empty()) return a;
  double best_len = -1.0;
  for (size_t k = 0; k < l.size(); ++k) {
    const Eigen::Vector2d e = l[(k + 1) % l.size()] - l[k];
    if (e.norm() > best_len) best_len = e.norm(), a.u = e.normalized();
  }
  if (best_len <= 0.0) a.u = Eigen::Vector2d::UnitX();
  a.v = Eigen::Vector2d(-a.u.y(), a.u.x());
  for (const auto& p : l) a.centre += p;
  a.centre /= static_cast<double>(l.size());
  for (const auto& p : l) {
    a.lo = std::min(a.lo, (p - a.centre).dot(a.u));
    a.hi = std::max(a.hi, (p - a.centre).dot(a.u));
    a.half_width = std::max(a.half_width, std::abs((p - a.centre).dot(a.v)));
  }
  return a;
}

void GrowCrossingsToBoundaries(std::vector<RawElement>* crossings,
                               const std::vector<RawElement>& boundaries, double max_m) {
  for (RawElement& c : *crossings) {
    if (c.line.size() != 4) continue;
    const CrossingAxes a = AxesOf(c);
    const Eigen::Vector2d &u = a.u, &v = a.v, &centre = a.centre;
    double lo = a.lo, hi = a.hi;
    const double half_w = a.half_width;
    for (int side : {-1, +1}) {
      double hit = std::numeric_limits<double>::infinity();
      for (const RawElement& b : boundaries) hit = std::min(hit, RayHit(centre, side * u, b.line));
      double& end = side > 0 ? hi : lo;
      const double have = std::abs(end);
      if (hit > have && hit <= have + max_m) end = side * hit;
    }
    c.line = {centre + lo * u - half_w * v, centre + hi * u - half_w * v,
              centre + hi * u + half_w * v, centre + lo * u + half_w * v};
  }
}

std::vector<RawElement> CutAtCrossings(std::vector<RawElement> lines,
                                       const std::vector<RawElement>& crossings, double margin_m,
                                       double min_length_m, bool along_only, EndKind cut_end) {
  if (crossings.empty()) return lines;
  std::vector<std::vector<Eigen::Vector2d>> grown;
  std::vector<Eigen::Vector2d> long_axis;
  for (const auto& c : crossings) {
    const CrossingAxes a = AxesOf(c);
    const Eigen::Vector2d &best = a.u, &across = a.v, &centre = a.centre;
    long_axis.push_back(best);
    // Crossings are rectangles: each corner moves out by the margin along both axes.
    std::vector<Eigen::Vector2d> g;
    for (const auto& p : c.line) {
      const Eigen::Vector2d d = p - centre;
      g.push_back(p + margin_m * ((d.dot(best) >= 0 ? 1.0 : -1.0) * best +
                                  (d.dot(across) >= 0 ? 1.0 : -1.0) * across));
    }
    grown.push_back(std::move(g));
  }
  std::vector<RawElement> out;
  for (auto& e : lines) {
    std::vector<char> inside(e.line.size(), 0);
    bool any = false;
    for (size_t i = 0; i < e.line.size(); ++i) {
      const Eigen::Vector2d t =
          e.line[std::min(i + 1, e.line.size() - 1)] - e.line[i > 0 ? i - 1 : 0];
      for (size_t k = 0; k < grown.size(); ++k) {
        if (along_only && std::abs(t.dot(long_axis[k])) <= kAlongCos * t.norm()) continue;
        if (InsidePolygon(e.line[i], grown[k])) inside[i] = 1, any = true;
      }
    }
    if (any)
      SplitWhereMarked(e, inside, cut_end, min_length_m, &out);
    else
      out.push_back(std::move(e));
  }
  return out;
}

namespace {

const double kKerbAlongCos = std::cos(25.0 * kPi / 180.0);
constexpr double kKerbOffAxisM = 2.0;     // kerb line to the zebra's long side
constexpr double kKerbShortOfEndM = 4.0;  // the kerb stops at most this far before the zebra
constexpr double kKerbPastEndM = 1.0;     // ... or this far inside it
constexpr double kZebraSideToleranceM = 0.5;
constexpr double kMinSideLegM = 3.0;

// Continues e's last point round a side road's corner (see the header); false
// if no crossing fits.
bool TurnAtEnd(RawElement* e, const std::vector<CrossingAxes>& crossings, const BevGrid& grid) {
  const Eigen::Vector2d tip = e->line.back();
  const Eigen::Vector2d d = OutwardDirection(e->line, true, 4.0);
  if (d.isZero()) return false;
  for (const CrossingAxes& a : crossings) {
    const double along = d.dot(a.u);
    if (std::abs(along) < kKerbAlongCos || d.dot(a.centre - tip) <= 0.0) continue;
    if (std::abs((tip - a.centre).dot(a.v)) > a.half_width + kKerbOffAxisM) continue;
    // The side road's kerb leaves at the zebra's near end: the tip stops a
    // little before it (the cut at the crossing) or just inside it.
    const double near_t = along > 0.0 ? a.lo : a.hi;
    const double ahead = (near_t - (tip - a.centre).dot(a.u)) * (along > 0.0 ? 1.0 : -1.0);
    if (ahead < -kKerbPastEndM || ahead > kKerbShortOfEndM) continue;
    const Eigen::Vector2d corner = tip + std::max(0.0, ahead) * d;
    // Away from the ego's road, which lies on the ego's side of this kerb; the
    // zebra must lie on the other side (else it is not in a side road's mouth).
    Eigen::Vector2d s(-d.y(), d.x());
    if (s.dot(tip) < 0.0) s = -s;
    if (s.dot(a.centre - tip) < -kZebraSideToleranceM) continue;
    const double leg = DistanceToEdge(corner, s, grid);
    if (leg < kMinSideLegM) continue;
    const double base = e->gap_m.back();
    double walked = 0.0;
    auto walk_to = [&](const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
      const double len = (to - from).norm();
      for (int k = 1; 0.5 * k < len; ++k) {
        const double t = 0.5 * k;
        e->line.push_back(from + (to - from) * (t / len));
        e->gap_m.push_back(base + walked + t);
      }
      e->line.push_back(to);
      walked += len;
      e->gap_m.push_back(base + walked);
    };
    if (ahead > 0.25) walk_to(tip, corner);
    walk_to(corner, corner + leg * s);
    e->end = EndKind::kExtended;
    e->extrap_end_m += walked;
    return true;
  }
  return false;
}

}  // namespace

void TurnKerbsIntoSideRoads(std::vector<RawElement>* boundaries,
                            const std::vector<RawElement>& crossings, const BevGrid& grid,
                            double min_length_m) {
  std::vector<CrossingAxes> axes;
  for (const auto& c : crossings) axes.push_back(AxesOf(c));
  for (RawElement& b : *boundaries) {
    if (b.closed || b.line.size() < 2 || PolylineLength(b.line, false) < min_length_m) continue;
    if (b.end == EndKind::kEvidence) TurnAtEnd(&b, axes, grid);
    if (b.start == EndKind::kEvidence) {
      ReverseElement(&b);
      TurnAtEnd(&b, axes, grid);
      ReverseElement(&b);
    }
  }
}

}  // namespace mapunc::mapping
