#include "mapping/crossing_cuts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

void GrowCrossingsToBoundaries(std::vector<RawElement>* crossings,
                               const std::vector<RawElement>& boundaries, double max_m) {
  for (RawElement& c : *crossings) {
    if (c.line.size() != 4) continue;
    // Axes and extents of the rectangle.
    const Eigen::Vector2d e0 = c.line[1] - c.line[0], e1 = c.line[2] - c.line[1];
    const Eigen::Vector2d u = (e0.norm() >= e1.norm() ? e0 : e1).normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& p : c.line) centre += 0.25 * p;
    double lo = 0.0, hi = 0.0, half_w = 0.0;
    for (const auto& p : c.line) {
      lo = std::min(lo, (p - centre).dot(u));
      hi = std::max(hi, (p - centre).dot(u));
      half_w = std::max(half_w, std::abs((p - centre).dot(v)));
    }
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
    Eigen::Vector2d best = Eigen::Vector2d::UnitX();
    double best_len = -1.0;
    for (size_t k = 0; k < c.line.size(); ++k) {
      const Eigen::Vector2d e = c.line[(k + 1) % c.line.size()] - c.line[k];
      if (e.norm() > best_len) best_len = e.norm(), best = e.normalized();
    }
    long_axis.push_back(best);
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& p : c.line) centre += p;
    centre /= static_cast<double>(c.line.size());
    // Crossings are rectangles: each corner moves out by the margin along both axes.
    const Eigen::Vector2d across(-best.y(), best.x());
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

}  // namespace mapunc::mapping
