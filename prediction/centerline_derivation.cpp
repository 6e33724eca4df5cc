// Lane centerlines from the lines that bound lanes, for maps without any.
#include <algorithm>
#include <cmath>

#include "prediction/map_context.hpp"

namespace mapunc::prediction {
namespace {

struct Hit {
  bool found = false;
  double lambda = 0.0;
  UncertainPoint at;
};

// First crossing of the ray p + lambda n (lambda in [lo, hi]) with `line`.
void CastRay(const Eigen::Vector2d& p, const Eigen::Vector2d& n, const Lane& line, double lo,
             double hi, Hit* best) {
  for (size_t k = 0; k + 1 < line.pts.size(); ++k) {
    const Eigen::Vector2d a = line.pts[k].p, b = line.pts[k + 1].p;
    const Eigen::Vector2d d = b - a;
    const double denom = n.x() * d.y() - n.y() * d.x();
    if (std::abs(denom) < 1e-9) continue;
    const Eigen::Vector2d ap = a - p;
    const double lambda = (ap.x() * d.y() - ap.y() * d.x()) / denom;
    const double w = (ap.x() * n.y() - ap.y() * n.x()) / denom;
    if (w < 0.0 || w > 1.0 || lambda < lo || lambda > hi) continue;
    if (best->found && lambda >= best->lambda) continue;
    best->found = true;
    best->lambda = lambda;
    best->at.p = a + w * d;
    // Neighbouring vertices of one line are strongly correlated: interpolate.
    best->at.cov = line.pts[k].cov.Scaled(1.0 - w) + line.pts[k + 1].cov.Scaled(w);
  }
}

double MeanDistance(const Lane& a, const Lane& b) {
  double sum = 0.0;
  for (const auto& pa : a.pts) {
    double best = 1e18;
    for (const auto& pb : b.pts) best = std::min(best, (pa.p - pb.p).squaredNorm());
    sum += std::sqrt(best);
  }
  return a.pts.empty() ? 1e18 : sum / a.pts.size();
}

}  // namespace

std::vector<Lane> DeriveCenterlines(const std::vector<Lane>& lines, double min_width_m,
                                    double max_width_m) {
  std::vector<Lane> one_way;
  for (size_t i = 0; i < lines.size(); ++i) {
    const Lane& line = lines[i];
    if (line.pts.size() < 2) continue;
    for (double side : {1.0, -1.0}) {
      std::vector<UncertainPoint> run;
      double conf = 1.0;
      auto flush = [&]() {
        if (run.size() >= 3) {
          Lane c = MakeLane(run, line.element_id, line.confidence * conf, true);
          bool duplicate = false;
          for (const Lane& o : one_way) {
            if (c.lo.x() > o.hi.x() + 1.0 || c.hi.x() < o.lo.x() - 1.0 ||
                c.lo.y() > o.hi.y() + 1.0 || c.hi.y() < o.lo.y() - 1.0)
              continue;  // boxes apart: cannot be within 1 m on average
            if (MeanDistance(c, o) < 1.0) {
              duplicate = true;
              break;
            }
          }
          if (!duplicate && c.Length() > 2.0) one_way.push_back(std::move(c));
        }
        run.clear();
        conf = 1.0;
      };
      for (size_t k = 0; k < line.pts.size(); ++k) {
        const size_t k0 = k == 0 ? 0 : k - 1, k1 = std::min(k + 1, line.pts.size() - 1);
        Eigen::Vector2d t = line.pts[k1].p - line.pts[k0].p;
        if (t.norm() < 1e-6) continue;
        t.normalize();
        const Eigen::Vector2d n = side * Eigen::Vector2d(-t.y(), t.x());
        Hit best;
        double best_conf = 0.0;
        const Eigen::Vector2d& q = line.pts[k].p;
        for (size_t j = 0; j < lines.size(); ++j) {
          if (j == i) continue;
          const Lane& o = lines[j];  // only lines whose box is within reach of the ray
          if (q.x() < o.lo.x() - max_width_m || q.x() > o.hi.x() + max_width_m ||
              q.y() < o.lo.y() - max_width_m || q.y() > o.hi.y() + max_width_m)
            continue;
          const bool had = best.found;
          const double before = best.lambda;
          CastRay(line.pts[k].p, n, lines[j], min_width_m, max_width_m, &best);
          if (best.found && (!had || best.lambda < before)) best_conf = lines[j].confidence;
        }
        if (!best.found) {
          flush();
          continue;
        }
        UncertainPoint m;
        m.p = 0.5 * (line.pts[k].p + best.at.p);
        m.cov = (line.pts[k].cov + best.at.cov).Scaled(0.25);
        conf = std::min(conf, best_conf);
        run.push_back(m);
      }
      flush();
    }
  }
  std::vector<Lane> out;
  for (const Lane& l : one_way) {
    out.push_back(l);
    std::vector<UncertainPoint> rev(l.pts.rbegin(), l.pts.rend());
    out.push_back(MakeLane(std::move(rev), l.element_id, l.confidence, true));
  }
  return out;
}

}  // namespace mapunc::prediction
