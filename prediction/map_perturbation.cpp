#include "prediction/map_perturbation.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace mapunc::prediction {
namespace {

// SplitMix64: a small, fully specified generator, so a seed gives the same map on every
// platform and library (std:: distributions are implementation-defined).
class Rng {
 public:
  Rng(uint64_t seed, uint64_t stream) : state_(seed * 0x9E3779B97F4A7C15ull ^ Mix(stream)) {}
  uint64_t Next() {
    state_ += 0x9E3779B97F4A7C15ull;
    return Mix(state_);
  }
  double Uniform() { return (Next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  double Laplace(double b) {
    const double u = Uniform() - 0.5;
    return -b * std::copysign(1.0, u) * std::log(std::max(1e-300, 1.0 - 2.0 * std::abs(u)));
  }
  double LogUniform(double lo, double hi) {
    return lo == hi ? lo : std::exp(Uniform(std::log(lo), std::log(hi)));
  }

 private:
  static uint64_t Mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t state_;
};

using V2 = Eigen::Vector2d;

std::vector<V2> PointsOf(const MapElement& e) {
  std::vector<V2> p;
  p.reserve(e.vertices.size());
  for (const MapVertex& v : e.vertices) p.emplace_back(v.x, v.y);
  return p;
}

// The part of an open polyline between arc fractions [f0, f1], resampled to n points.
std::vector<V2> Portion(const std::vector<V2>& pts, double f0, double f1, size_t n) {
  std::vector<double> s(pts.size(), 0.0);
  for (size_t k = 1; k < pts.size(); ++k) s[k] = s[k - 1] + (pts[k] - pts[k - 1]).norm();
  std::vector<V2> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const double target = s.back() * (f0 + (f1 - f0) * i / std::max<size_t>(1, n - 1));
    size_t k = 0;
    while (k + 2 < pts.size() && s[k + 1] < target) ++k;
    const double len = s[k + 1] - s[k];
    const double w = len > 0.0 ? std::clamp((target - s[k]) / len, 0.0, 1.0) : 0.0;
    out.push_back(pts[k] + w * (pts[k + 1] - pts[k]));
  }
  return out;
}

// Every draw one element needs, taken in a fixed order whatever is used.
struct ElementDraws {
  double scale, shift_x, shift_y, angle;
  bool drop, cut, cut_from_start, add_false;
  double keep;
  double false_offset, false_scale, false_shift_x, false_shift_y, false_angle;
};

ElementDraws Draw(Rng& rng, const MapPerturbationOptions& o) {
  ElementDraws d{};
  d.scale = rng.LogUniform(o.scale_min_m, o.scale_max_m);
  d.shift_x = rng.Laplace(d.scale);
  d.shift_y = rng.Laplace(d.scale);
  d.angle = rng.Laplace(d.scale / o.rotation_arm_m);
  d.drop = rng.Uniform() < o.drop_rate;
  d.cut = rng.Uniform() < o.boundary_cut_rate;
  d.cut_from_start = rng.Uniform() < 0.5;
  d.keep = rng.Uniform(o.cut_keep_min, o.cut_keep_max);
  d.add_false = rng.Uniform() < o.false_line_rate;
  d.false_offset =
      rng.Uniform(o.false_offset_min_m, o.false_offset_max_m) * (rng.Uniform() < 0.5 ? -1.0 : 1.0);
  d.false_scale = rng.LogUniform(o.scale_min_m, o.scale_max_m);
  d.false_shift_x = rng.Laplace(d.false_scale);
  d.false_shift_y = rng.Laplace(d.false_scale);
  d.false_angle = rng.Laplace(d.false_scale / o.rotation_arm_m);
  return d;
}

// Moves the points rigidly (rotation about their centre, then shift) and writes them with
// the oracle scale of that error (plus `extra_b`, a deterministic offset, in quadrature).
void Place(const std::vector<V2>& pts, double scale, double angle, V2 shift, double extra_b,
           double arm, MapElement* e) {
  V2 centre = V2::Zero();
  for (const V2& p : pts) centre += p;
  centre /= std::max<size_t>(1, pts.size());
  const double c = std::cos(angle), s = std::sin(angle);
  e->vertices.clear();
  for (const V2& p : pts) {
    const V2 r = p - centre;
    const V2 q = centre + V2(c * r.x() - s * r.y(), s * r.x() + c * r.y()) + shift;
    MapVertex v;
    v.x = q.x();
    v.y = q.y();
    v.b_x = std::hypot(extra_b, scale * std::sqrt(1.0 + (r.y() / arm) * (r.y() / arm)));
    v.b_y = std::hypot(extra_b, scale * std::sqrt(1.0 + (r.x() / arm) * (r.x() / arm)));
    e->vertices.push_back(v);
  }
}

}  // namespace

MapPerturbationOptions ParseMapPerturbationOptions(ConfigReader cfg) {
  MapPerturbationOptions o;
  o.seed = static_cast<uint64_t>(cfg.Int("seed", 0, 1 << 30));
  o.draws = cfg.Int("draws", 1, 64);
  o.scale_min_m = cfg.Double("scale_min_m", 0.001, 20.0);
  o.scale_max_m = cfg.Double("scale_max_m", o.scale_min_m, 20.0);
  o.rotation_arm_m = cfg.Double("rotation_arm_m", 0.1, 1000.0);
  o.drop_rate = cfg.Double("drop_rate", 0.0, 1.0);
  o.false_line_rate = cfg.Double("false_line_rate", 0.0, 1.0);
  o.false_offset_min_m = cfg.Double("false_offset_min_m", 0.0, 50.0);
  o.false_offset_max_m = cfg.Double("false_offset_max_m", o.false_offset_min_m, 50.0);
  o.boundary_cut_rate = cfg.Double("boundary_cut_rate", 0.0, 1.0);
  o.cut_keep_min = cfg.Double("cut_keep_min", 0.01, 1.0);
  o.cut_keep_max = cfg.Double("cut_keep_max", o.cut_keep_min, 1.0);
  return o;
}

VectorMap PerturbMap(const VectorMap& truth, const MapPerturbationOptions& o, uint64_t stream,
                     PerturbationCounts* counts) {
  Rng rng(o.seed, stream);
  VectorMap out = truth;
  out.elements.clear();
  uint32_t next_id = 0;
  for (const MapElement& e : truth.elements) next_id = std::max(next_id, e.id + 1);
  PerturbationCounts n;
  std::vector<MapElement> false_lines;
  for (const MapElement& e : truth.elements) {
    ++n.elements;
    const ElementDraws d = Draw(rng, o);
    if (e.vertices.size() < 2) {
      out.elements.push_back(e);
      continue;
    }
    const std::vector<V2> pts = PointsOf(e);
    if (d.add_false) {
      // Beside the true line, along the normal of its chord.
      V2 chord = pts.back() - pts.front();
      if (e.closed || chord.norm() < 1e-6) chord = V2(1.0, 0.0);
      const V2 normal = V2(-chord.y(), chord.x()).normalized();
      std::vector<V2> moved = pts;
      for (V2& p : moved) p += d.false_offset * normal;
      MapElement f = e;
      f.id = next_id++;
      Place(moved, d.false_scale, d.false_angle, V2(d.false_shift_x, d.false_shift_y),
            std::abs(d.false_offset), o.rotation_arm_m, &f);
      false_lines.push_back(std::move(f));
      ++n.false_lines;
    }
    if (d.drop) {
      ++n.dropped;
      continue;
    }
    std::vector<V2> kept = pts;
    if (d.cut && !e.closed && e.Label() == MapClass::kBoundary) {
      kept = d.cut_from_start ? Portion(pts, 0.0, d.keep, pts.size())
                              : Portion(pts, 1.0 - d.keep, 1.0, pts.size());
      ++n.cut;
    }
    MapElement p = e;
    Place(kept, d.scale, d.angle, V2(d.shift_x, d.shift_y), 0.0, o.rotation_arm_m, &p);
    out.elements.push_back(std::move(p));
  }
  for (auto& f : false_lines) out.elements.push_back(std::move(f));
  out.producer = truth.producer + "+perturbed";
  if (counts) *counts = n;
  return out;
}

}  // namespace mapunc::prediction
