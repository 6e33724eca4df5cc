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

std::vector<CrossingAxes> AxesOfAll(const std::vector<RawElement>& crossings) {
  std::vector<CrossingAxes> axes(crossings.size());
  std::transform(crossings.begin(), crossings.end(), axes.begin(), AxesOf);
  return axes;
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
      if (hit > have && hit <= have + max_m) {
        c.grown_m += hit - have;
        end = side * hit;
      } else if (hit > have + max_m) {
        ++c.open_ends;
      }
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

const double kAcrossZebraCos = std::cos(25.0 * kPi / 180.0);  // a lane line crossing a zebra
const double kSideRoadCos = std::cos(45.0 * kPi / 180.0);     // ... across the ego's heading

// Where e's end (the last point when at_end), continued straight, meets a
// crossing it runs across: the distances to the zebra's near and far edges;
// nothing when it does not.
struct ZebraAhead {
  double near_m = std::numeric_limits<double>::infinity();
  double far_m = std::numeric_limits<double>::infinity();
};
ZebraAhead AheadToCrossing(const RawElement& e, bool at_end, const Eigen::Vector2d& d,
                           const CrossingAxes& a) {
  const Eigen::Vector2d tip = at_end ? e.line.back() : e.line.front();
  const double dv = d.dot(a.v);
  if (std::abs(dv) < kAcrossZebraCos) return {};
  const double to_centre = -(tip - a.centre).dot(a.v) / dv;
  const double half_depth = a.half_width / std::abs(dv);
  const double along = (tip + to_centre * d - a.centre).dot(a.u);
  if (along < a.lo || along > a.hi) return {};
  return {to_centre - half_depth, to_centre + half_depth};
}

}  // namespace

void ContinueDividersToCrossings(std::vector<RawElement>* dividers,
                                 const std::vector<RawElement>& crossings,
                                 const ZebraEndOptions& o) {
  const std::vector<CrossingAxes> axes = AxesOfAll(crossings);
  for (RawElement& e : *dividers) {
    if (e.closed || e.line.size() < 2) continue;
    for (bool at_end : {false, true}) {
      EndKind& kind = at_end ? e.end : e.start;
      if (kind != EndKind::kEvidence && kind != EndKind::kVisible && kind != EndKind::kAtCrossing)
        continue;
      const Eigen::Vector2d d = OutwardDirection(e.line, at_end, 4.0);
      if (d.isZero()) continue;
      // A side road's lane lines (across the ego's heading) run on under its
      // zebra to the junction, a kerb stone's width beyond it; the ego's
      // road's end at the zebra, which lies in the junction.
      const bool side_road = std::abs(d.x()) < kSideRoadCos;
      double ahead = std::numeric_limits<double>::infinity();
      for (const CrossingAxes& a : axes) {
        const ZebraAhead z = AheadToCrossing(e, at_end, d, a);
        if (z.near_m < -o.margin_m - 0.5 || z.near_m > o.max_gap_m) continue;
        ahead = std::min(ahead, side_road ? z.far_m + o.side_road_past_m : z.near_m - o.margin_m);
      }
      if (!std::isfinite(ahead)) continue;
      if (ahead > 0.25) ContinueStraight(&e, at_end, d, ahead);
      kind = EndKind::kAtCrossing;
    }
  }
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
  const std::vector<CrossingAxes> axes = AxesOfAll(crossings);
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
