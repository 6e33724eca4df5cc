#include "mapping/crossing_detection.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mapunc::mapping {

double MedianInside(const RawElement& polygon, const cv::Mat& background, const BevGrid& grid) {
  std::vector<cv::Point> poly;
  for (const auto& p : polygon.line) {
    const Eigen::Vector2d g = grid.ToGrid(p);
    poly.emplace_back(static_cast<int>(std::lround(g.y())), static_cast<int>(std::lround(g.x())));
  }
  const cv::Rect box = cv::boundingRect(poly) & cv::Rect(0, 0, grid.cols, grid.rows);
  if (box.area() <= 0) return -1.0;
  cv::Mat mask(box.size(), CV_8UC1, cv::Scalar(0));
  for (auto& q : poly) q -= box.tl();
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255));
  std::vector<double> v;
  for (int r = 0; r < box.height; ++r)
    for (int c = 0; c < box.width; ++c)
      if (mask.at<uint8_t>(r, c)) v.push_back(background.at<uint8_t>(box.y + r, box.x + c));
  return v.empty() ? -1.0 : Median(v);
}

std::vector<RawElement> FindCrossings(std::vector<Piece>& pieces, const BevGrid& grid,
                                      const ExtractionOptions& o, double noise) {
  const int n = static_cast<int>(pieces.size());
  std::vector<int> cand;
  for (int i = 0; i < n; ++i) {
    const Piece& p = pieces[i];
    if (p.width >= 0.75 * o.crossing_stripe_min_m && p.width <= 1.5 * o.crossing_stripe_max_m &&
        p.length >= 1.0 && p.length <= 10.0)
      cand.push_back(i);
  }
  UnionFind uf(n);
  const double max_step = 2.0 * o.crossing_stripe_max_m + 0.6;
  for (size_t a = 0; a < cand.size(); ++a) {
    for (size_t b = a + 1; b < cand.size(); ++b) {
      const Piece& pa = pieces[cand[a]];
      const Piece& pb = pieces[cand[b]];
      if (AngleBetweenAxes(pa.u, pb.u) > o.angle_gates.stripes_parallel_deg * kPi / 180.0) continue;
      const Eigen::Vector2d d = pb.centre - pa.centre;
      const double lat = std::abs(d.dot(pa.v)), lon = std::abs(d.dot(pa.u));
      if (lat < 0.2) continue;
      if (lon > 0.5 * std::min(pa.length, pb.length)) continue;
      // Farther apart side by side: the same crossing with stripes hidden
      // between them (a car, a pedestrian, their smear) if the two line up
      // closely and are of one length.
      const bool aligned = lon < 0.25 * std::min(pa.length, pb.length) &&
                           std::abs(pa.length - pb.length) < 0.25 * std::max(pa.length, pb.length);
      if (lat > max_step && !(aligned && lat <= max_step + o.crossing_hidden_stripes_m)) continue;
      uf.Unite(cand[a], cand[b]);
    }
  }
  std::vector<std::vector<int>> groups(n);
  for (int i : cand) groups[uf.Find(i)].push_back(i);
  std::vector<RawElement> out;
  for (auto g : groups) {
    if (static_cast<int>(g.size()) < o.crossing_min_stripes) continue;
    // Stripes of one crossing have one length; a dash or a stop line that
    // happens to lie beside them does not.
    std::vector<double> lens;
    for (int i : g) lens.push_back(pieces[i].length);
    const double med = Median(lens);
    g.erase(std::remove_if(g.begin(), g.end(),
                           [&](int i) { return std::abs(pieces[i].length - med) > 0.35 * med; }),
            g.end());
    if (static_cast<int>(g.size()) < o.crossing_min_stripes) continue;
    // Hidden stripes join parts of one zebra; they do not make one out of the
    // dashes of neighbouring lanes, which line up too (the dash pattern starts
    // afresh on every road piece) but lie a lane apart: enough stripes must sit
    // at a zebra's pitch beside another.
    int pitched = 0;
    for (int i : g) {
      for (int j : g) {
        if (i == j) continue;
        const double lat = std::abs((pieces[j].centre - pieces[i].centre).dot(pieces[i].v));
        if (lat >= 0.2 && lat <= o.crossing_max_stripe_pitch_m) {
          ++pitched;
          break;
        }
      }
    }
    if (pitched < o.crossing_min_stripes) continue;
    std::vector<Eigen::Vector2d> pts;
    double csum = 0;
    size_t cn = 0;
    for (int i : g) {
      pieces[i].in_crossing = true;
      pts.insert(pts.end(), pieces[i].pts.begin(), pieces[i].pts.end());
      for (float k : pieces[i].contrast) csum += k, ++cn;
    }
    // The zebra's frame: u along the stripes, w across them. Along w the
    // outermost stripes bound it; along u the stripes' median ends do, as the
    // ends blur along the camera rays (coarse ground sampling far away) and
    // the longest-looking stripe overstates the zebra's width.
    const Piece& first = pieces[g.front()];
    const Eigen::Vector2d u = first.u, w(-u.y(), u.x());
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : pts) c += p;
    c /= static_cast<double>(pts.size());
    double wlo = 1e9, whi = -1e9;
    for (const auto& p : pts) {
      const double t = (p - c).dot(w);
      wlo = std::min(wlo, t), whi = std::max(whi, t);
    }
    std::vector<double> lo, hi;
    for (int i : g) {
      const Piece& p = pieces[i];
      lo.push_back((p.centre - c).dot(u) + p.tmin);
      hi.push_back((p.centre - c).dot(u) + p.tmax);
    }
    const double mlo = Median(lo), mhi = Median(hi);
    // Spread: how unevenly the stripe ends line up with the polygon's edges.
    double dev = 0;
    for (size_t k = 0; k < lo.size(); ++k) dev += std::abs(lo[k] - mlo) + std::abs(hi[k] - mhi);
    // Cell centres lie half a cell inside the paint across the stripes; along
    // them the ends' blur already reaches past it (found stripes are ~0.3 m
    // longer than painted on the dev drives, so no margin is added there).
    const double h = 0.5 * grid.cell_m;
    out.push_back(CrossingElement(c, w, wlo - h, whi + h, u, mlo, mhi, static_cast<int>(g.size()),
                                  cn ? csum / cn : 0.0, noise, dev / (2.0 * lo.size())));
  }
  return out;
}

RawElement CrossingElement(const Eigen::Vector2d& origin, const Eigen::Vector2d& a, double a_lo,
                           double a_hi, const Eigen::Vector2d& b, double b_lo, double b_hi,
                           int stripes, double contrast, double noise, double spread_m) {
  RawElement e;
  e.cls = MapClass::kPedCrossing;
  e.closed = true;
  for (const auto& [s, t] : {std::pair{a_lo, b_lo}, std::pair{a_hi, b_lo}, std::pair{a_hi, b_hi},
                             std::pair{a_lo, b_hi}}) {
    e.line.push_back(origin + s * a + t * b);
    e.gap_m.push_back(0.0);
  }
  e.spread_m = spread_m;
  e.contrast = contrast;
  e.snr = e.contrast / std::max(1.0, noise);
  e.quality = std::min(1.0, stripes / 6.0) * std::min(1.0, e.snr / 8.0);
  e.start = e.end = EndKind::kEvidence;
  return e;
}
}  // namespace mapunc::mapping
