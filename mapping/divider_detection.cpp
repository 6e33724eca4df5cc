#include "mapping/divider_detection.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mapping/curvature_breaks.hpp"
#include "mapping/dash_splits.hpp"
#include "mapping/texture_noise.hpp"

namespace mapunc::mapping {
namespace {

// Distance from p along direction d (unit) to the border of the range box.
double DistanceToRangeEdge(const Eigen::Vector2d& p, const Eigen::Vector2d& d, const BevGrid& g) {
  double best = 1e9;
  const double hx = g.range_x_m / 2.0, hy = g.range_y_m / 2.0;
  if (d.x() > 1e-9) best = std::min(best, (hx - p.x()) / d.x());
  if (d.x() < -1e-9) best = std::min(best, (-hx - p.x()) / d.x());
  if (d.y() > 1e-9) best = std::min(best, (hy - p.y()) / d.y());
  if (d.y() < -1e-9) best = std::min(best, (-hy - p.y()) / d.y());
  return std::max(0.0, best);
}

// Fits an ordered polyline to the points of a chain of pieces: bins along the
// chain's principal axis, the median lateral offset per bin, linear
// interpolation over bins without evidence (recording the gap).
RawElement FitLine(const std::vector<const Piece*>& chain, const cv::Mat& observed,
                   const BevGrid& grid, const ExtractionOptions& o) {
  std::vector<Eigen::Vector2d> pts;
  double csum = 0;
  size_t cn = 0;
  for (const Piece* p : chain) {
    pts.insert(pts.end(), p->pts.begin(), p->pts.end());
    for (float k : p->contrast) csum += k, ++cn;
  }
  Piece all;
  all.pts = pts;
  DescribePiece(&all, grid.cell_m);
  const double bin = 1.0;
  const int nb = std::max(1, static_cast<int>(std::ceil((all.tmax - all.tmin) / bin)) + 1);
  std::vector<std::vector<double>> off(nb), tt(nb);
  for (const auto& p : pts) {
    const double t = (p - all.centre).dot(all.u), s = (p - all.centre).dot(all.v);
    const int b = std::clamp(static_cast<int>((t - all.tmin) / bin), 0, nb - 1);
    off[b].push_back(s);
    tt[b].push_back(t);
  }
  std::vector<double> bt, bs;  // supported bins: mean t, median offset
  for (int b = 0; b < nb; ++b) {
    if (off[b].empty()) continue;
    bt.push_back(std::accumulate(tt[b].begin(), tt[b].end(), 0.0) / tt[b].size());
    bs.push_back(Median(off[b]));
  }
  auto offset_at = [&](double t) {
    if (t <= bt.front()) return bs.front();
    if (t >= bt.back()) return bs.back();
    const size_t k = std::upper_bound(bt.begin(), bt.end(), t) - bt.begin();
    const double a = (t - bt[k - 1]) / std::max(1e-9, bt[k] - bt[k - 1]);
    return bs[k - 1] + a * (bs[k] - bs[k - 1]);
  };
  auto gap_at = [&](double t) {
    const size_t k = std::lower_bound(bt.begin(), bt.end(), t) - bt.begin();
    double g = 1e9;
    if (k < bt.size()) g = std::min(g, std::abs(bt[k] - t));
    if (k > 0) g = std::min(g, std::abs(bt[k - 1] - t));
    return std::max(0.0, g - bin);  // within a bin of evidence counts as supported
  };
  RawElement e;
  e.cls = MapClass::kDivider;
  const double step = 0.5;
  for (double t = all.tmin; t <= all.tmax + 1e-9; t += step) {
    e.line.push_back(all.centre + t * all.u + offset_at(t) * all.v);
    e.gap_m.push_back(gap_at(t));
  }
  if (e.line.size() < 2) {
    e.line.push_back(all.centre + all.tmax * all.u + offset_at(all.tmax) * all.v);
    e.gap_m.push_back(0.0);
  }
  double dev = 0;
  for (const auto& p : pts) {
    const double t = (p - all.centre).dot(all.u), s = (p - all.centre).dot(all.v);
    dev += std::abs(s - offset_at(t));
  }
  e.spread_m = dev / std::max<size_t>(1, pts.size());
  e.contrast = cn ? csum / cn : 0.0;

  // Ends: clipped by the range edge, or extrapolated to it when close, or
  // where the evidence stops.
  auto unseen = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d g = grid.ToGrid(p);
    const int r = static_cast<int>(g.x()), c = static_cast<int>(g.y());
    if (r < 0 || c < 0 || r >= grid.rows || c >= grid.cols) return false;
    return observed.at<uint8_t>(r, c) == 0;
  };
  auto finish_end = [&](bool at_start) {
    const Eigen::Vector2d p = at_start ? e.line.front() : e.line.back();
    const Eigen::Vector2d d = at_start ? -all.u : all.u;
    const double to_edge = DistanceToRangeEdge(p, d, grid);
    if (to_edge <= 2.0 * grid.cell_m) return EndKind::kRangeEdge;
    // Continue straight through ground no camera saw (no evidence either
    // way), and over the last few metres to the range edge; stop where seen
    // ground shows no line.
    std::vector<Eigen::Vector2d> ext;
    std::vector<double> gaps;
    const double base = at_start ? e.gap_m.front() : e.gap_m.back();
    bool reached = false;
    for (double s = step;; s += step) {
      if (s >= to_edge) {
        ext.push_back(p + to_edge * d);
        gaps.push_back(base + to_edge);
        reached = true;
        break;
      }
      const Eigen::Vector2d q = p + s * d;
      if (!unseen(q) && to_edge > o.extend_to_edge_m) break;
      ext.push_back(q);
      gaps.push_back(base + s);
    }
    if (at_start) {
      std::reverse(ext.begin(), ext.end());
      std::reverse(gaps.begin(), gaps.end());
      e.line.insert(e.line.begin(), ext.begin(), ext.end());
      e.gap_m.insert(e.gap_m.begin(), gaps.begin(), gaps.end());
    } else {
      e.line.insert(e.line.end(), ext.begin(), ext.end());
      e.gap_m.insert(e.gap_m.end(), gaps.begin(), gaps.end());
    }
    double ext_len = 0;
    for (size_t k = 1; k < ext.size(); ++k) ext_len += (ext[k] - ext[k - 1]).norm();
    if (!ext.empty()) ext_len += (at_start ? (ext.back() - p) : (ext.front() - p)).norm();
    (at_start ? e.extrap_start_m : e.extrap_end_m) = ext_len;
    return reached ? EndKind::kExtended : EndKind::kEvidence;
  };
  e.start = finish_end(true);
  e.end = finish_end(false);
  return e;
}

// How many of a chain's pieces follow the one before at the chain's own rhythm: the gap
// between them along the line within half to twice the median gap. The dashes of a lane
// line are painted at one pitch; pieces that line up by chance are not.
int PiecesInRhythm(const std::vector<const Piece*>& chain, const Eigen::Vector2d& along) {
  if (chain.size() < 2) return 0;
  std::vector<std::pair<double, double>> spans;
  for (const Piece* p : chain) {
    const double c = p->centre.dot(along);
    spans.emplace_back(c - 0.5 * p->length, c + 0.5 * p->length);
  }
  std::sort(spans.begin(), spans.end());
  std::vector<double> gaps;
  for (size_t k = 1; k < spans.size(); ++k)
    gaps.push_back(std::max(0.0, spans[k].first - spans[k - 1].second));
  const double pitch = Median(gaps);
  return static_cast<int>(std::count_if(
      gaps.begin(), gaps.end(), [&](double g) { return g >= 0.5 * pitch && g <= 2.0 * pitch; }));
}

}  // namespace

// Lane dividers: thin pieces joined along their direction (dashes).
std::vector<RawElement> FindDividers(const std::vector<Piece>& pieces, const cv::Mat& gray,
                                     const cv::Mat& observed, const BevGrid& grid,
                                     const ExtractionOptions& o, double noise,
                                     std::vector<RoadCut>* piece_cuts, const PaintTest* paint) {
  std::vector<int> cand;
  for (int i = 0; i < static_cast<int>(pieces.size()); ++i) {
    const Piece& p = pieces[i];
    if (p.in_crossing) continue;
    if (p.width > o.marking_max_width_m || p.length < 0.6) continue;
    if (p.length < 3.0 * p.width) continue;  // blobs are not line pieces
    cand.push_back(i);
  }
  std::sort(cand.begin(), cand.end(),
            [&](int a, int b) { return pieces[a].length > pieces[b].length; });
  // Each piece's side contrast, once: the paint test here, the lines' own below.
  std::vector<double> side_of(pieces.size(), 0.0);
  std::vector<char> is_paint(pieces.size(), 1);
  for (int i : cand) {
    side_of[i] = SideContrast(pieces[i], gray, grid, o.marking_side_m);
    if (!paint) continue;
    const double gain = paint->gain.empty() ? 1.0 : MeanAlong(paint->gain, pieces[i].pts, grid);
    is_paint[i] = side_of[i] * gain >= paint->min_side;
  }
  UnionFind uf(static_cast<int>(pieces.size()));
  for (size_t a = 0; a < cand.size(); ++a) {
    for (size_t b = a + 1; b < cand.size(); ++b) {
      if (is_paint[cand[a]] != is_paint[cand[b]]) continue;
      const Piece& pa = pieces[cand[a]];
      const Piece& pb = pieces[cand[b]];
      if (AngleBetweenAxes(pa.u, pb.u) > o.angle_gates.dash_join_deg * kPi / 180.0) continue;
      // Nearest ends, in a's frame.
      const Eigen::Vector2d a0 = pa.centre + pa.tmin * pa.u, a1 = pa.centre + pa.tmax * pa.u;
      const Eigen::Vector2d b0 = pb.centre + pb.tmin * pb.u, b1 = pb.centre + pb.tmax * pb.u;
      double best = 1e9;
      Eigen::Vector2d ea = a0, eb = b0;
      for (const auto& x : {a0, a1})
        for (const auto& y : {b0, b1})
          if ((x - y).norm() < best) best = (x - y).norm(), ea = x, eb = y;
      const double lat = std::abs((pb.centre - pa.centre).dot(pa.v));
      const double lat_end = std::abs((eb - ea).dot(pa.v));
      const double along = std::abs((eb - ea).dot(pa.u));
      // In line with each other: b on a's extension, and a on b's (a short piece's
      // direction carried across a long gap reaches far sideways).
      const double lat_b = std::abs((pb.centre - pa.centre).dot(pb.v));
      if (std::max(lat, lat_b) > o.join_lateral_m + 0.05 * along && lat_end > o.join_lateral_m)
        continue;
      if (along > o.dash_join_gap_m) continue;
      // Overlapping side by side (a double line) is not a continuation.
      const double tb = (pb.centre - pa.centre).dot(pa.u);
      if (std::abs(tb) < 0.5 * (pa.length + pb.length) - 0.5 && lat > 0.2) continue;
      uf.Unite(cand[a], cand[b]);
    }
  }
  std::vector<std::vector<const Piece*>> chains(pieces.size());
  for (int i : cand) chains[uf.Find(i)].push_back(&pieces[i]);
  std::vector<RawElement> out;
  std::vector<DashedLine> dashed;
  double centre_lateral = 1e9;  // the nearest long solid line on the ego's left
  for (const auto& ch : chains) {
    if (ch.empty()) continue;
    double evidence = 0;
    for (const Piece* p : ch) evidence += p->length;
    RawElement e = FitLine(ch, observed, grid, o);
    double side = 0.0, cells = 0.0;
    for (const Piece* p : ch) {
      side += side_of[p - pieces.data()] * p->pts.size();
      cells += p->pts.size();
    }
    e.side_contrast = cells > 0 ? side / cells : 0.0;
    DashedLine dl;
    const bool is_dashed = DashSplits(ch, e, observed, grid, o.dash_pattern, &dl);
    if (is_dashed) {
      dashed.push_back(dl);
    } else if (ch.size() <= 3 && evidence > 15.0) {
      const Eigen::Vector2d a = e.line.front(), b = e.line.back();
      if (std::abs(b.x() - a.x()) > 1.0) {
        const double lat = a.y() + (0.0 - a.x()) * (b.y() - a.y()) / (b.x() - a.x());
        if (lat > 0.5 && lat < centre_lateral) centre_lateral = lat;
      }
    }
    const double len = PolylineLength(e.line, false);
    if (len < o.min_divider_length_m || evidence < 0.5 * o.min_divider_length_m) continue;
    e.snr = e.contrast / std::max(1.0, noise);
    const Eigen::Vector2d along = (e.line.back() - e.line.front()).normalized();
    const double in_line = evidence + o.piece_evidence_m * PiecesInRhythm(ch, along);
    e.quality = std::min(1.0, in_line / 8.0) * DividerSnrTerm(e.snr);
    if (o.side_quality && e.contrast > 0.0)
      e.quality *= std::clamp(e.side_contrast / e.contrast, 0.0, 1.0);
    // A solid line whose paint stops in seen ground ends there (a dashed
    // line's last dash says less: the next may be hidden or too fine to see).
    if (!is_dashed && ch.size() <= 2) {
      if (e.start == EndKind::kEvidence) e.start = EndKind::kVisible;
      if (e.end == EndKind::kEvidence) e.end = EndKind::kVisible;
    }
    out.push_back(std::move(e));
  }
  std::vector<RoadCut> chosen = ChooseSplits(dashed, centre_lateral);
  // Straight/bend transitions end a piece on every line of the road.
  for (const auto& e : out) {
    if (PolylineLength(e.line, false) < 20.0) continue;
    for (const CurvatureBreak& br : FindCurvatureBreaks(e)) {
      // A bend near a lone dash finding is the better evidence of the two.
      bool known = false;
      for (auto& c : chosen)
        if (std::abs((c.point - br.point).dot(c.dir)) < 5.0) {
          if (!c.corroborated) c = {br.point, br.tangent, true};
          known = true;
        }
      if (!known) chosen.push_back({br.point, br.tangent, true});
    }
  }
  *piece_cuts = std::move(chosen);
  return out;
}
}  // namespace mapunc::mapping
