#include "mapping/element_extraction.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "mapping/corner_joining.hpp"
#include "mapping/crossing_cuts.hpp"
#include "mapping/curvature_breaks.hpp"
#include "mapping/kerb_lines.hpp"
#include "mapping/line_extension.hpp"
#include "mapping/line_suppression.hpp"
#include "mapping/radial_lines.hpp"

namespace mapunc::mapping {
namespace {

// A connected blob of marking evidence, described by its principal axes.
struct Piece {
  std::vector<Eigen::Vector2d> pts;  // cell centres, ego metres
  std::vector<float> contrast;       // top-hat value per cell
  Eigen::Vector2d centre{0, 0};
  Eigen::Vector2d u{1, 0};    // major axis (x component >= 0)
  Eigen::Vector2d v{0, 1};    // minor axis
  double tmin = 0, tmax = 0;  // extent along u about centre
  double length = 0, width = 0;
  double mean_contrast = 0;
  bool in_crossing = false;
};

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(int n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int Find(int a) { return p[a] == a ? a : p[a] = Find(p[a]); }
  void Unite(int a, int b) { p[Find(a)] = Find(b); }
};

void Describe(Piece* pc, double cell) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pc->pts) c += p;
  c /= static_cast<double>(pc->pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pc->pts) cov += (p - c) * (p - c).transpose();
  cov /= static_cast<double>(pc->pts.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  Eigen::Vector2d u = es.eigenvectors().col(1);
  if (u.x() < 0 || (std::abs(u.x()) < 1e-9 && u.y() < 0)) u = -u;
  pc->centre = c;
  pc->u = u;
  pc->v = Eigen::Vector2d(-u.y(), u.x());
  pc->tmin = 1e9, pc->tmax = -1e9;
  for (const auto& p : pc->pts) {
    const double t = (p - c).dot(u);
    pc->tmin = std::min(pc->tmin, t);
    pc->tmax = std::max(pc->tmax, t);
  }
  pc->length = pc->tmax - pc->tmin + cell;
  pc->width = pc->pts.size() * cell * cell / pc->length;
  double s = 0;
  for (float k : pc->contrast) s += k;
  pc->mean_contrast = s / std::max<size_t>(1, pc->contrast.size());
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

double AngleBetweenAxes(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::min(1.0, std::abs(a.dot(b))));
}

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
  Describe(&all, grid.cell_m);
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

// Pieces of marking evidence: top-hat above threshold, connected.
std::vector<Piece> FindPieces(const cv::Mat& tophat, const cv::Mat& observed, double threshold,
                              const BevGrid& grid) {
  cv::Mat mask = (tophat > threshold) & observed;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<Piece> pieces(std::max(0, n - 1));
  for (int r = 0; r < labels.rows; ++r) {
    const int* lr = labels.ptr<int>(r);
    const uint8_t* th = tophat.ptr<uint8_t>(r);
    for (int c = 0; c < labels.cols; ++c) {
      if (lr[c] <= 0) continue;
      Piece& p = pieces[lr[c] - 1];
      p.pts.push_back(grid.CellCentre(r, c));
      p.contrast.push_back(th[c]);
    }
  }
  std::vector<Piece> out;
  for (auto& p : pieces) {
    if (p.pts.size() < 3) continue;
    Describe(&p, grid.cell_m);
    out.push_back(std::move(p));
  }
  return out;
}

// Zebra crossings: three or more parallel stripes side by side.
constexpr double kHiddenStripesM = 8.0;  // at most this much of a crossing hidden between stripes
// Zebra stripes are painted about 1 m apart (centre to centre); 2 m still
// allows one stripe lost in between. Lanes are 3 m and more apart.
constexpr double kMaxStripePitchM = 2.0;
constexpr double kCrossingCutMarginM = 0.3;  // dividers end this far outside a crossing
// Boundaries are cut where they run along a crossing's long axis within this of it
// (fitted on the dev drives: 0 / 1.0 / 1.5 / 2.5 m gave boundary AP 0.487 / 0.496 /
// 0.481 / 0.445); a boundary passing a crossing's short end (a kerb beside a zebra
// across the ego's road) is left whole.
constexpr double kBoundaryCrossingCutM = 1.0;
// Crossings are grown along their long axis to a boundary at most this far
// beyond their found stripes (dev drives: 6 / 10 / 15 / 22 m gave crossing AP
// 0.526 / 0.574 / 0.609 / 0.609, 0.471 without).
constexpr double kCrossingGrowM = 15.0;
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
      if (AngleBetweenAxes(pa.u, pb.u) > 15.0 * kPi / 180.0) continue;
      const Eigen::Vector2d d = pb.centre - pa.centre;
      const double lat = std::abs(d.dot(pa.v)), lon = std::abs(d.dot(pa.u));
      if (lat < 0.2) continue;
      if (lon > 0.5 * std::min(pa.length, pb.length)) continue;
      // Farther apart side by side: the same crossing with stripes hidden
      // between them (a car, a pedestrian, their smear) if the two line up
      // closely and are of one length.
      const bool aligned = lon < 0.25 * std::min(pa.length, pb.length) &&
                           std::abs(pa.length - pb.length) < 0.25 * std::max(pa.length, pb.length);
      if (lat > max_step && !(aligned && lat <= max_step + kHiddenStripesM)) continue;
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
        if (lat >= 0.2 && lat <= kMaxStripePitchM) {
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
    RawElement e;
    e.cls = MapClass::kPedCrossing;
    e.closed = true;
    // Cell centres lie half a cell inside the paint across the stripes; along
    // them the ends' blur already reaches past it (found stripes are ~0.3 m
    // longer than painted on the dev drives, so no margin is added there).
    const double h = 0.5 * grid.cell_m;
    for (const auto& [a, b] : {std::pair{wlo - h, mlo}, std::pair{whi + h, mlo},
                               std::pair{whi + h, mhi}, std::pair{wlo - h, mhi}}) {
      e.line.push_back(c + a * w + b * u);
      e.gap_m.push_back(0.0);
    }
    // Spread: how unevenly the stripe ends line up with the polygon's edges.
    double dev = 0;
    for (size_t k = 0; k < lo.size(); ++k) dev += std::abs(lo[k] - mlo) + std::abs(hi[k] - mhi);
    e.spread_m = dev / (2.0 * lo.size());
    e.contrast = cn ? csum / cn : 0.0;
    e.snr = e.contrast / std::max(1.0, noise);
    e.quality = std::min(1.0, g.size() / 6.0) * std::min(1.0, e.snr / 8.0);
    e.start = e.end = EndKind::kEvidence;
    out.push_back(std::move(e));
  }
  return out;
}

// Where one road piece's markings end and the next one's begin. The map's
// dividers are separate elements per road piece, and the dash pattern restarts
// at every piece: a dash longer or shorter than the others, or a shorter gap,
// marks the boundary. Each irregularity gives two hypotheses (the pattern may
// run either way along the line).
struct SplitCandidate {
  Eigen::Vector2d h1, h2;  // pattern running against / along the line's +x direction
  Eigen::Vector2d u;       // road direction there
  double lateral = 0.0;    // the line's offset (ego y) where it was found
};

// A regular dashed line (dash and gap lengths repeat) and its irregularities.
struct DashedLine {
  double lo = 0, hi = 0;  // extent along the ego x axis
  double lateral = 0;
  std::vector<SplitCandidate> candidates;
};

bool DashSplits(const std::vector<const Piece*>& chain, const RawElement& line,
                const cv::Mat& observed, const BevGrid& grid, DashedLine* out) {
  if (chain.size() < 3 || line.line.size() < 2) return false;
  Eigen::Vector2d o = line.line.front();
  Eigen::Vector2d u = (line.line.back() - o).normalized();
  if (u.x() < 0) o = line.line.back(), u = -u;
  auto cut_short = [&](const Eigen::Vector2d& p) {  // beyond a dash end: unseen or outside
    const Eigen::Vector2d g = grid.ToGrid(p);
    const int r = static_cast<int>(g.x()), c = static_cast<int>(g.y());
    if (r < 0 || c < 0 || r >= grid.rows || c >= grid.cols) return true;
    return observed.at<uint8_t>(r, c) == 0;
  };
  struct Dash {
    double a, b;
    bool clipped;
  };
  std::vector<Dash> d;
  for (const Piece* p : chain) {
    const Eigen::Vector2d e0 = p->centre + p->tmin * p->u, e1 = p->centre + p->tmax * p->u;
    double a = (e0 - o).dot(u), b = (e1 - o).dot(u);
    if (a > b) std::swap(a, b);
    const bool clipped = cut_short(o + (a - 0.6) * u) || cut_short(o + (b + 0.6) * u);
    d.push_back({a, b + grid.cell_m, clipped});
  }
  std::sort(d.begin(), d.end(), [](const Dash& x, const Dash& y) { return x.a < y.a; });
  std::vector<double> lens, gaps;
  for (size_t i = 0; i < d.size(); ++i) {
    if (!d[i].clipped) lens.push_back(d[i].b - d[i].a);
    if (i + 1 < d.size() && !d[i].clipped && !d[i + 1].clipped) gaps.push_back(d[i + 1].a - d[i].b);
  }
  if (lens.size() < 2 || gaps.size() < 1) return false;
  const double dash = Median(lens), gap = Median(gaps);
  if (dash < 1.5 || dash > 5.0 || gap < 2.0 || gap > 12.0) return false;  // not a dash pattern
  int regular = 0;
  for (double l : lens) regular += std::abs(l - dash) < 0.5;
  if (regular < 2) return false;
  out->lo = (o + d.front().a * u).x();
  out->hi = (o + d.back().b * u).x();
  out->lateral = o.y() + (0.0 - o.x()) * (std::abs(u.x()) > 1e-6 ? u.y() / u.x() : 0.0);
  auto add = [&](double against, double along) {
    out->candidates.push_back({o + against * u, o + along * u, u, out->lateral});
  };
  for (size_t i = 0; i < d.size(); ++i) {
    if (d[i].clipped) continue;
    const double len = d[i].b - d[i].a;
    // Pattern running against +x: the piece boundary is where its first dash
    // ends (a + dash), at a truncated dash's near end, or right after a dash
    // followed by a short gap; running along +x, mirrored.
    if (len > dash + 0.7)
      add(d[i].a + dash, d[i].b - dash);
    else if (len < dash - 0.7)
      add(d[i].a, d[i].b);
    if (i + 1 < d.size() && !d[i + 1].clipped && d[i + 1].a - d[i].b < gap - 0.8)
      add(d[i].b, d[i + 1].a);
  }
  return true;
}

// Chooses the cuts. Right-hand traffic: the ego drives along the road's
// reference direction, so lines beyond the solid centre line on its left
// have their pattern running against +x, the others along it. A cut is
// corroborated when it is seen on two lines or only one dashed line covers
// that place; the corroborated ones are taken first, so a lone finding nearby
// is merged into them.
std::vector<RoadCut> ChooseSplits(const std::vector<DashedLine>& lines, double centre_lateral) {
  std::vector<SplitCandidate> picks;
  for (const auto& l : lines)
    for (auto c : l.candidates) {
      c.h1 = c.lateral > centre_lateral ? c.h1 : c.h2;
      picks.push_back(c);
    }
  std::vector<RoadCut> found;
  for (size_t i = 0; i < picks.size(); ++i) {
    const SplitCandidate& k = picks[i];
    int agree = 0, covering = 0;
    for (size_t j = 0; j < picks.size(); ++j)
      if (j != i && std::abs(picks[j].lateral - k.lateral) > 1.0 &&
          std::abs((picks[j].h1 - k.h1).dot(k.u)) < 1.0)
        ++agree;
    for (const auto& l : lines) covering += k.h1.x() > l.lo + 1.0 && k.h1.x() < l.hi - 1.0;
    found.push_back({k.h1, k.u, agree > 0 || covering <= 1});
  }
  std::stable_partition(found.begin(), found.end(),
                        [](const RoadCut& c) { return c.corroborated; });
  std::vector<RoadCut> cuts;
  for (const RoadCut& k : found) {
    bool merged = false;
    for (const auto& m : cuts) merged |= std::abs((m.point - k.point).dot(m.dir)) < 2.5;
    if (!merged) cuts.push_back(k);
  }
  return cuts;
}

// Cuts every divider roughly along a split's direction where it crosses the
// split's cross-section.
std::vector<RawElement> CutAtSplits(std::vector<RawElement> lines,
                                    const std::vector<RoadCut>& cuts) {
  for (const auto& cut : cuts) {
    std::vector<RawElement> next;
    for (auto& e : lines) {
      const Eigen::Vector2d dir = (e.line.back() - e.line.front());
      if (dir.norm() < 1e-6 ||
          std::abs(dir.normalized().dot(cut.dir)) < std::cos(20.0 * kPi / 180.0)) {
        next.push_back(std::move(e));
        continue;
      }
      size_t k = 1;
      bool found = false;
      for (; k < e.line.size(); ++k) {
        const double s0 = (e.line[k - 1] - cut.point).dot(cut.dir),
                     s1 = (e.line[k] - cut.point).dot(cut.dir);
        if ((s0 < 0) != (s1 < 0)) {
          found = true;
          break;
        }
      }
      const Eigen::Vector2d n(-cut.dir.y(), cut.dir.x());
      if (!found || std::abs((e.line[k - 1] - cut.point).dot(n)) > 25.0) {
        next.push_back(std::move(e));
        continue;
      }
      const double s0 = (e.line[k - 1] - cut.point).dot(cut.dir),
                   s1 = (e.line[k] - cut.point).dot(cut.dir);
      const double f = s0 / (s0 - s1);
      const Eigen::Vector2d p = e.line[k - 1] + f * (e.line[k] - e.line[k - 1]);
      const double g = e.gap_m[k - 1] + f * (e.gap_m[k] - e.gap_m[k - 1]);
      RawElement a = e, b = e;
      a.line.assign(e.line.begin(), e.line.begin() + k);
      a.gap_m.assign(e.gap_m.begin(), e.gap_m.begin() + k);
      a.line.push_back(p), a.gap_m.push_back(g);
      a.end = EndKind::kEvidence;
      a.extrap_end_m = 0.0;
      b.line.assign(e.line.begin() + k, e.line.end());
      b.gap_m.assign(e.gap_m.begin() + k, e.gap_m.end());
      b.line.insert(b.line.begin(), p), b.gap_m.insert(b.gap_m.begin(), g);
      b.start = EndKind::kEvidence;
      b.extrap_start_m = 0.0;
      for (RawElement* part : {&a, &b})
        if (PolylineLength(part->line, false) >= 1.5) next.push_back(std::move(*part));
    }
    lines = std::move(next);
  }
  return lines;
}

// Lane dividers: thin pieces joined along their direction (dashes).
std::vector<RawElement> FindDividers(const std::vector<Piece>& pieces, const cv::Mat& observed,
                                     const BevGrid& grid, const ExtractionOptions& o, double noise,
                                     std::vector<RoadCut>* piece_cuts) {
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
  UnionFind uf(static_cast<int>(pieces.size()));
  for (size_t a = 0; a < cand.size(); ++a) {
    for (size_t b = a + 1; b < cand.size(); ++b) {
      const Piece& pa = pieces[cand[a]];
      const Piece& pb = pieces[cand[b]];
      if (AngleBetweenAxes(pa.u, pb.u) > 12.0 * kPi / 180.0) continue;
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
      if (lat > o.join_lateral_m + 0.05 * along && lat_end > o.join_lateral_m) continue;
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
    DashedLine dl;
    const bool is_dashed = DashSplits(ch, e, observed, grid, &dl);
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
    e.quality = std::min(1.0, evidence / 8.0) * std::min(1.0, e.snr / 8.0);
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

// Joins open lines of one class whose ends face each other across a gap
// (occluded or unobserved ground between them): the bridge gets gap_m.
Eigen::Vector2d EndTangent(const std::vector<Eigen::Vector2d>& l, bool at_end) {
  const size_t n = l.size();
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  if (at_end) {
    size_t k = n - 1;
    while (k > 0 && (l[n - 1] - l[k]).norm() < 2.0) --k;
    d = l[n - 1] - l[k];
  } else {
    size_t k = 0;
    while (k + 1 < n && (l[k] - l[0]).norm() < 2.0) ++k;
    d = l[0] - l[k];
  }
  return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
}

std::vector<RawElement> JoinCollinear(std::vector<RawElement> lines, double max_gap,
                                      double max_lateral) {
  const double cos_max = std::cos(25.0 * kPi / 180.0);
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < lines.size() && !merged; ++i) {
      for (size_t j = 0; j < lines.size() && !merged; ++j) {
        if (i == j || lines[i].closed || lines[j].closed) continue;
        for (int flip = 0; flip < 4 && !merged; ++flip) {
          RawElement a = lines[i], b = lines[j];
          if (flip & 1) ReverseElement(&a);
          if (flip & 2) ReverseElement(&b);
          const Eigen::Vector2d pa = a.line.back(), pb = b.line.front();
          const Eigen::Vector2d ta = EndTangent(a.line, true), tb = -EndTangent(b.line, false);
          const Eigen::Vector2d gap = pb - pa;
          const double d = gap.norm();
          if (d > max_gap || ta.dot(tb) < cos_max) continue;
          if (d > 1.0 && gap.normalized().dot(ta) < cos_max) continue;
          if (std::abs(gap.dot(Eigen::Vector2d(-ta.y(), ta.x()))) > max_lateral + 0.1 * d) continue;
          const double la = PolylineLength(a.line, false), lb = PolylineLength(b.line, false);
          RawElement m = a;
          for (double s = 0.5; s < d; s += 0.5) {
            m.line.push_back(pa + gap * (s / d));
            m.gap_m.push_back(std::min(s, d - s));
          }
          m.line.insert(m.line.end(), b.line.begin(), b.line.end());
          m.gap_m.insert(m.gap_m.end(), b.gap_m.begin(), b.gap_m.end());
          m.end = b.end;
          m.extrap_end_m = b.extrap_end_m;
          m.spread_m = (a.spread_m * la + b.spread_m * lb) / std::max(1e-6, la + lb);
          m.quality = std::max(a.quality, b.quality);
          m.contrast = std::max(a.contrast, b.contrast);
          lines[i] = std::move(m);
          lines.erase(lines.begin() + j);
          merged = true;
        }
      }
    }
  }
  return lines;
}

// Road boundaries: the outline of the asphalt region around the ego.
std::vector<RawElement> FindBoundaries(const cv::Mat& background, const cv::Mat& observed,
                                       double asphalt, double threshold, const BevGrid& grid,
                                       const ExtractionOptions& o) {
  std::vector<RawElement> out;
  cv::Mat diff;
  cv::absdiff(background, cv::Scalar(asphalt), diff);
  cv::Mat road = diff <= threshold;
  const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
  cv::morphologyEx(road, road, cv::MORPH_CLOSE, k5);
  cv::morphologyEx(road, road, cv::MORPH_OPEN, k5);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(road, labels, stats, centroids, 8, CV_32S);
  if (n <= 1) return out;
  // The road component: the largest one reaching the ego's surroundings.
  const Eigen::Vector2d lo = grid.ToGrid({8.0, 3.0}), hi = grid.ToGrid({-8.0, -3.0});
  std::vector<int> count(n, 0);
  for (int r = std::max(0, static_cast<int>(lo.x()));
       r < std::min(grid.rows, static_cast<int>(hi.x())); ++r)
    for (int c = std::max(0, static_cast<int>(lo.y()));
         c < std::min(grid.cols, static_cast<int>(hi.y())); ++c)
      ++count[labels.at<int>(r, c)];
  int best = -1;
  for (int i = 1; i < n; ++i)
    if (count[i] > 0 &&
        (best < 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)))
      best = i;
  if (best < 0) return out;
  cv::Mat comp = labels == best;
  // Cells near unobserved ground or the grid border carry no boundary evidence.
  cv::Mat unseen = observed == 0;
  cv::dilate(unseen, unseen, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(comp, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  const double min_hole_cells = 12.0 / (grid.cell_m * grid.cell_m);
  for (size_t ci = 0; ci < contours.size(); ++ci) {
    const auto& ct = contours[ci];
    const bool hole = hierarchy[ci][3] >= 0;
    if (hole && std::abs(cv::contourArea(ct)) < min_hole_cells) continue;
    const int m = static_cast<int>(ct.size());
    if (m < 8) continue;
    std::vector<char> valid(m);
    std::vector<char> at_border(m);
    for (int i = 0; i < m; ++i) {
      const cv::Point& p = ct[i];
      at_border[i] = p.x <= 1 || p.y <= 1 || p.x >= grid.cols - 2 || p.y >= grid.rows - 2;
      valid[i] = !at_border[i] && !unseen.at<uint8_t>(p.y, p.x);
    }
    int start = 0;
    while (start < m && valid[start]) ++start;
    const bool all_valid = start == m;
    if (all_valid) start = 0;
    // Walk once around the ring from an invalid point, cutting runs of valid ones.
    std::vector<std::vector<int>> runs;
    std::vector<int> cur;
    for (int k = 0; k <= m; ++k) {
      const int i = (start + k) % m;
      if (k < m && valid[i]) {
        cur.push_back(i);
      } else if (!cur.empty()) {
        runs.push_back(cur);
        cur.clear();
      }
    }
    for (const auto& run : runs) {
      const int len = static_cast<int>(run.size());
      if (len * grid.cell_m < o.min_boundary_length_m) continue;
      std::vector<Eigen::Vector2d> raw(len);
      for (int k = 0; k < len; ++k) {
        const cv::Point& p = ct[run[k]];
        raw[k] = grid.FromGrid(p.y + 0.5, p.x + 0.5);
      }
      // Moving average over ~1 m smooths the cell staircase.
      const int h = std::max(1, static_cast<int>(std::lround(0.5 / grid.cell_m)));
      std::vector<Eigen::Vector2d> smooth(len);
      for (int k = 0; k < len; ++k) {
        Eigen::Vector2d s = Eigen::Vector2d::Zero();
        int cnt = 0;
        for (int j = std::max(0, k - h); j <= std::min(len - 1, k + h); ++j) s += raw[j], ++cnt;
        smooth[k] = s / cnt;
      }
      // Cut at sharp turns: a kerb turns gently; the outline of a parked car,
      // a pedestrian or an occluded patch turns sharply. The smooth pieces
      // are joined again across such excursions below.
      const int w = std::max(2, static_cast<int>(std::lround(0.9 / grid.cell_m)));
      std::vector<int> breaks;
      for (int k = w; k + w < len; ++k) {
        const Eigen::Vector2d d0 = smooth[k] - smooth[k - w], d1 = smooth[k + w] - smooth[k];
        if (d0.norm() < 1e-6 || d1.norm() < 1e-6) continue;
        if (d0.normalized().dot(d1.normalized()) < std::cos(35.0 * kPi / 180.0))
          breaks.push_back(k);
      }
      std::vector<std::pair<int, int>> parts;  // [k0, k1)
      int k0 = 0;
      for (size_t bi = 0; bi < breaks.size(); ++bi) {
        const int k = breaks[bi];
        if (k - w > k0) parts.push_back({k0, k - w});
        k0 = k + w;
      }
      if (len > k0) parts.push_back({k0, len});
      const int before = (run.front() - 1 + m) % m, after = (run.back() + 1) % m;
      for (const auto& [p0, p1] : parts) {
        if ((p1 - p0) * grid.cell_m < o.min_boundary_length_m) continue;
        RawElement e;
        e.cls = MapClass::kBoundary;
        double dev = 0;
        for (int k = p0; k < p1; ++k) dev += (raw[k] - smooth[k]).norm();
        e.spread_m = dev / (p1 - p0);
        const int step = std::max(1, h);
        for (int k = p0; k < p1; k += step) e.line.push_back(smooth[k]), e.gap_m.push_back(0.0);
        if ((e.line.back() - smooth[p1 - 1]).norm() > 1e-9)
          e.line.push_back(smooth[p1 - 1]), e.gap_m.push_back(0.0);
        e.start = p0 == 0 && at_border[before] ? EndKind::kRangeEdge : EndKind::kEvidence;
        e.end = p1 == len && at_border[after] ? EndKind::kRangeEdge : EndKind::kEvidence;
        // Boundary contrast: the background step across the edge.
        e.contrast = threshold;
        // Kerbs run smooth and long; outlines of parked cars and shadows wiggle.
        const double chord = (smooth[p1 - 1] - smooth[p0]).norm();
        const double arc = std::max(1e-6, PolylineLength(e.line, false));
        const double straight = std::min(1.0, chord / arc);
        e.quality = std::min(1.0, arc / 15.0) * straight * straight;
        out.push_back(std::move(e));
      }
    }
  }
  return out;
}

// Centerlines: midway between neighbouring roughly parallel lines 2.5-5 m apart.
std::vector<RawElement> FindCenterlines(const std::vector<RawElement>& lines) {
  std::vector<RawElement> out;
  for (size_t a = 0; a < lines.size(); ++a) {
    for (size_t b = a + 1; b < lines.size(); ++b) {
      const auto& la = lines[a].line;
      const auto& lb = lines[b].line;
      if (la.size() < 2 || lb.size() < 2) continue;
      std::vector<Eigen::Vector2d> mid;
      std::vector<double> gaps;
      for (size_t i = 0; i < la.size(); ++i) {
        double best = 1e9;
        size_t bj = 0;
        for (size_t j = 0; j < lb.size(); ++j) {
          const double d = (la[i] - lb[j]).norm();
          if (d < best) best = d, bj = j;
        }
        if (best < 2.5 || best > 5.0 || bj == 0 || bj + 1 == lb.size()) continue;
        mid.push_back(0.5 * (la[i] + lb[bj]));
        gaps.push_back(std::max(lines[a].gap_m[i], lines[b].gap_m[bj]));
      }
      if (mid.size() < 8) continue;
      RawElement e;
      e.cls = MapClass::kCenterline;
      e.line = mid;
      e.gap_m = gaps;
      e.spread_m = 0.5 * (lines[a].spread_m + lines[b].spread_m);
      e.contrast = std::min(lines[a].contrast, lines[b].contrast);
      e.snr = std::min(lines[a].snr, lines[b].snr);
      e.quality = 0.8 * std::min(lines[a].quality, lines[b].quality);
      out.push_back(std::move(e));
    }
  }
  return out;
}

constexpr double kMinBoundaryFinalM = 10.0;
constexpr double kWellSeenBoundaryM = 30.0;

}  // namespace

std::vector<RawElement> ExtractElements(const BevImage& bev, const BevGrid& grid,
                                        const ExtractionOptions& o,
                                        const RoadCutChooser& choose_cuts, ExtractionDebug* debug) {
  std::vector<RawElement> out;
  if (bev.gray.empty() || cv::countNonZero(bev.observed) == 0) return out;
  // Unobserved cells take the median observed brightness so morphology sees no edge there.
  std::vector<uint8_t> seen_values;
  seen_values.reserve(bev.gray.total());
  for (size_t i = 0; i < bev.gray.total(); i += 7)
    if (bev.observed.data[i]) seen_values.push_back(bev.gray.data[i]);
  if (seen_values.empty()) return out;
  std::nth_element(seen_values.begin(), seen_values.begin() + seen_values.size() / 2,
                   seen_values.end());
  const uint8_t fill = seen_values[seen_values.size() / 2];
  cv::Mat gray = bev.gray.clone();
  gray.setTo(cv::Scalar(fill), bev.observed == 0);

  // Top-hat: brightness above the local background, with the background
  // being the opening by a square wider than any stripe (removes markings).
  const int k = static_cast<int>(std::ceil(o.crossing_stripe_max_m / grid.cell_m)) | 1;
  cv::Mat background, tophat;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k + 2, k + 2));
  cv::morphologyEx(gray, background, cv::MORPH_OPEN, kernel);
  cv::subtract(gray, background, tophat);

  // Noise level of the top-hat (robust: median absolute value over seen cells).
  std::vector<double> th;
  th.reserve(bev.gray.total() / 5);
  for (size_t i = 0; i < tophat.total(); i += 5)
    if (bev.observed.data[i]) th.push_back(tophat.data[i]);
  const double noise = std::max(1.0, 1.4826 * Median(th));
  std::vector<double> sorted = th;
  std::sort(sorted.begin(), sorted.end());
  const double p995 =
      sorted.empty() ? 0.0 : sorted[static_cast<size_t>(0.995 * (sorted.size() - 1))];
  const double threshold = std::max(4.0 * noise + 2.0, std::min(o.marking_contrast, 0.4 * p995));

  std::vector<Piece> pieces = FindPieces(tophat, bev.observed, threshold, grid);
  std::vector<RawElement> crossings = FindCrossings(pieces, grid, o, noise);
  std::vector<RoadCut> piece_cuts;
  std::vector<RawElement> dividers =
      FindDividers(pieces, bev.observed, grid, o, noise, &piece_cuts);
  if (choose_cuts) {
    piece_cuts = choose_cuts(std::move(piece_cuts));
  } else {
    piece_cuts.erase(std::remove_if(piece_cuts.begin(), piece_cuts.end(),
                                    [](const RoadCut& c) { return !c.corroborated; }),
                     piece_cuts.end());
  }

  // Asphalt brightness: the background around the ego (its own lane).
  std::vector<double> near;
  const Eigen::Vector2d lo = grid.ToGrid({10.0, 1.5}), hi = grid.ToGrid({-10.0, -1.5});
  for (int r = std::max(0, static_cast<int>(lo.x()));
       r < std::min(grid.rows, static_cast<int>(hi.x())); ++r)
    for (int c = std::max(0, static_cast<int>(lo.y()));
         c < std::min(grid.cols, static_cast<int>(hi.y())); ++c)
      if (bev.observed.at<uint8_t>(r, c)) near.push_back(background.at<uint8_t>(r, c));
  const double asphalt = near.empty() ? fill : Median(near);
  // Darker scenes (night) have proportionally smaller steps at the kerb.
  const double road_threshold =
      std::max(3.0 * noise, o.road_contrast * std::clamp(asphalt / 80.0, 0.35, 1.5));
  std::vector<RawElement> region =
      FindBoundaries(background, bev.observed, asphalt, road_threshold, grid, o);
  for (auto& b : region) b.snr = road_threshold / std::max(1.0, noise);
  // Kerb stones found as bright lines are the boundary where they are seen;
  // the region outline fills in elsewhere.
  std::vector<RawElement> boundaries =
      TakeKerbs(&dividers, background, bev.observed, asphalt, road_threshold, grid, 0.12);
  region = TrimAlongKerbs(region, boundaries, 1.0, o.min_boundary_length_m);
  boundaries.insert(boundaries.end(), region.begin(), region.end());
  if (o.radial_reject_m > 0.0) {
    // A painted line along the heading may pass under the rig (the ego changing lanes).
    constexpr double kAlongHeadingRad = 10.0 * kPi / 180.0;
    auto radial = [&](const RawElement& e) { return PointsAtRig(e.line, o.radial_reject_m); };
    boundaries.erase(std::remove_if(boundaries.begin(), boundaries.end(), radial),
                     boundaries.end());
    dividers.erase(std::remove_if(dividers.begin(), dividers.end(),
                                  [&](const RawElement& e) {
                                    return AngleToHeading(e.line) > kAlongHeadingRad && radial(e);
                                  }),
                   dividers.end());
  }
  // Lines are cut into road pieces once the kerbs are taken from them (a kerb
  // is judged on the whole line; dev drives: mAP 0.475 -> 0.476).
  dividers = CutAtSplits(std::move(dividers), piece_cuts);
  // Corners first: the two legs' ends at a junction are then taken, so the kerbs
  // before and after a side road's mouth are not joined straight across it.
  if (o.join_corners) boundaries = JoinCorners(std::move(boundaries));
  boundaries = JoinCollinear(std::move(boundaries), 15.0, 1.2);
  // A kerb runs on beyond where it was last seen (parked cars, the limit of
  // the finest camera's range) far more often than it ends: the road the ego
  // is on crosses the whole range. Short pieces are too unsure of direction.
  for (auto& b : boundaries) {
    const double seen = PolylineLength(b.line, false);
    if (seen < 8.0) continue;
    ExtendEndsToEdge(&b, grid, o.boundary_extend_m);
    // A line continued from a short piece of evidence is the likelier wrong:
    // ranked by how much of it was seen.
    b.quality *= std::min(1.0, seen / kWellSeenBoundaryM);
  }
  // A bright line along a found road edge is the kerb stone, not a divider.
  dividers.erase(std::remove_if(dividers.begin(), dividers.end(),
                                [&](const RawElement& d) {
                                  for (const auto& b : boundaries) {
                                    int near = 0;
                                    for (const auto& p : d.line) {
                                      double best = 1e9;
                                      for (const auto& q : b.line)
                                        best = std::min(best, (p - q).squaredNorm());
                                      near += best < 0.8 * 0.8;
                                    }
                                    if (near > 0.6 * d.line.size()) return true;
                                  }
                                  return false;
                                }),
                 dividers.end());

  // A kerb never runs along a zebra: where a boundary does (continued or joined
  // straight across the mouth of a side road, whose crossing lies there) it is cut.
  // Where the kerb goes on from there (round the corner) is unseen: an evidence end.
  boundaries = CutAtCrossings(std::move(boundaries), crossings, kBoundaryCrossingCutM, 0.0,
                              /*along_only=*/true, EndKind::kEvidence);
  // The kerb now ends at the side road's crossing, the side road's kerb a
  // crossing's depth away: join the corner again, with a wider gap (dev drives:
  // 3 / 5 / 8 m gave boundary AP 0.522 / 0.536 / 0.537, 0.504 without).
  if (o.join_corners) {
    CornerOptions at_mouth;
    at_mouth.max_gap_m = 5.0;
    boundaries = JoinCorners(std::move(boundaries), at_mouth);
  }
  // What is left free at a side road's mouth turns into the side road, whose
  // kerbs are mostly hidden from the ego's road (corner buildings, parked cars).
  if (o.side_road_kerbs)
    TurnKerbsIntoSideRoads(&boundaries, crossings, grid, o.min_boundary_length_m);
  // Boundaries shorter than this after continuing to the range edge are
  // fragments (of smears, cars, shadows), not the road edge.
  boundaries.erase(std::remove_if(boundaries.begin(), boundaries.end(),
                                  [](const RawElement& b) {
                                    return PolylineLength(b.line, false) < kMinBoundaryFinalM;
                                  }),
                   boundaries.end());
  boundaries = SuppressDuplicateLines(std::move(boundaries), MapClass::kBoundary, 1.0, 0.5);
  if (o.boundary_range_inset_m > 0.0)
    for (auto& b : boundaries) EndAtRangeInset(&b, grid, o.boundary_range_inset_m);
  GrowCrossingsToBoundaries(&crossings, boundaries, kCrossingGrowM);
  dividers =
      CutAtCrossings(std::move(dividers), crossings, kCrossingCutMarginM, o.min_divider_length_m,
                     /*along_only=*/false,
                     o.continue_to_crossing_m > 0.0 ? EndKind::kAtCrossing : EndKind::kVisible);
  if (o.continue_to_crossing_m > 0.0) {
    ZebraEndOptions zebra;
    zebra.max_gap_m = o.continue_to_crossing_m;
    ContinueDividersToCrossings(&dividers, crossings, zebra);
  }
  dividers = SuppressDuplicateLines(std::move(dividers), MapClass::kDivider, 0.5, 0.5);

  if (debug) {
    debug->marking_threshold = threshold;
    debug->noise_level = noise;
    debug->asphalt_level = asphalt;
    debug->pieces = static_cast<int>(pieces.size());
  }
  out.insert(out.end(), dividers.begin(), dividers.end());
  out.insert(out.end(), crossings.begin(), crossings.end());
  out.insert(out.end(), boundaries.begin(), boundaries.end());
  if (o.centerlines) {
    std::vector<RawElement> lines = dividers;
    lines.insert(lines.end(), boundaries.begin(), boundaries.end());
    std::vector<RawElement> centre = FindCenterlines(lines);
    out.insert(out.end(), centre.begin(), centre.end());
  }
  return out;
}

}  // namespace mapunc::mapping
