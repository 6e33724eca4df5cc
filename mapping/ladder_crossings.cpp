#include "mapping/ladder_crossings.hpp"

#include <algorithm>
#include <cmath>

#include "mapping/crossing_detection.hpp"

namespace mapunc::mapping {
namespace {

constexpr double kRailBandM = 0.5;      // a 0.3 m rail and its blur
constexpr double kRailCoverage = 0.7;   // share of the ladder's length each rail must cover
constexpr double kMaxRungWidthM = 1.0;  // wider: a block of paint, not a rung
constexpr double kMinRungPitchM = 0.5;
constexpr double kMaxRungFill = 0.6;  // rungs cover at most this share of the ladder's length
// A ladder is at least a rail's gap deep and wide, and its paint (area over
// length) at least this wide: two rails and the rungs, seen in part.
constexpr double kMinLadderSideM = 1.5;
constexpr double kMinLadderFillWidthM = 0.5;

double ExtentAcross(const Piece& p) {
  double lo = 1e18, hi = -1e18;
  for (const auto& q : p.pts) {
    const double t = (q - p.centre).dot(p.v);
    lo = std::min(lo, t), hi = std::max(hi, t);
  }
  return hi - lo;
}

// The runs [begin, end) of indices in [0, n) where `on` holds. A single index
// short inside a run is bridged: a rail's row, or a rung's column, cut
// obliquely by the cells may fall short.
template <typename On>
std::vector<std::pair<int, int>> Runs(int n, On on) {
  std::vector<std::pair<int, int>> runs;
  for (int i = 0; i < n;) {
    if (!on(i)) {
      ++i;
      continue;
    }
    int end = i;
    while (end < n && (on(end) || (end + 1 < n && on(end + 1)))) ++end;
    runs.emplace_back(i, end);
    i = end;
  }
  return runs;
}

// Rails: runs of rows (cell-high, along the rails) each holding cells along at
// least half the piece's length; rungs: columns between two rails filled across
// at least half the ground between them. Other paint joined to the ladder (a lane
// line running into it, a stop line beside it) is left out.
LadderFit FitOriented(const Piece& piece, const Eigen::Vector2d& along, double cell_m,
                      int min_rungs, double max_pitch_m, double min_gap_m, double max_gap_m) {
  LadderFit f;
  f.along = along;
  f.across = Eigen::Vector2d(-along.y(), along.x());
  const size_t n = piece.pts.size();
  std::vector<double> s(n), t(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d = piece.pts[i] - piece.centre;
    s[i] = d.dot(f.along);
    t[i] = d.dot(f.across);
  }
  const double s0 = *std::min_element(s.begin(), s.end());
  const double t0 = *std::min_element(t.begin(), t.end());
  const int columns =
      static_cast<int>(std::floor((*std::max_element(s.begin(), s.end()) - s0) / cell_m)) + 1;
  const int rows =
      static_cast<int>(std::floor((*std::max_element(t.begin(), t.end()) - t0) / cell_m)) + 1;
  if (columns * cell_m < std::max(2.0, (min_rungs - 1) * kMinRungPitchM) || rows < 4) return f;
  std::vector<int> grid(static_cast<size_t>(rows) * columns, 0);
  std::vector<int> row_count(rows, 0);
  for (size_t i = 0; i < n; ++i) {
    const int c = std::min(columns - 1, static_cast<int>((s[i] - s0) / cell_m));
    const int r = std::min(rows - 1, static_cast<int>((t[i] - t0) / cell_m));
    if (!grid[r * columns + c]) ++row_count[r];
    grid[r * columns + c] = 1;
  }
  // Rails: runs of nearly full rows, no thicker than a rail and its blur.
  struct Rail {
    int r0, r1;  // rows [r0, r1)
  };
  std::vector<Rail> rails;
  for (const auto& [r, e] : Runs(rows, [&](int q) { return 2 * row_count[q] >= columns; })) {
    std::vector<char> seen(columns, 0);
    for (int q = r; q < e; ++q)
      for (int c = 0; c < columns; ++c) seen[c] = seen[c] || grid[q * columns + c];
    const double cover = static_cast<double>(std::count(seen.begin(), seen.end(), 1)) / columns;
    if ((e - r) * cell_m <= 2.0 * kRailBandM && cover >= kRailCoverage) rails.push_back({r, e});
  }
  // The pair of rails with the most rungs between them.
  for (size_t a = 0; a < rails.size(); ++a) {
    for (size_t b = a + 1; b < rails.size(); ++b) {
      const double gap = (rails[b].r1 - rails[a].r0) * cell_m;
      const int inner = rails[b].r0 - rails[a].r1;
      if (gap < min_gap_m || gap > max_gap_m || inner < 2) continue;
      std::vector<double> centres;
      int rung_columns = 0;
      auto full = [&](int c) {
        int k = 0;
        for (int q = rails[a].r1; q < rails[b].r0; ++q) k += grid[q * columns + c];
        return 2 * k >= inner;
      };
      for (const auto& [c, e] : Runs(columns, full)) {
        rung_columns += e - c;
        if ((e - c) * cell_m <= kMaxRungWidthM) centres.push_back(s0 + 0.5 * (c + e) * cell_m);
      }
      if (static_cast<int>(centres.size()) < std::max(min_rungs, f.rungs + 1)) continue;
      if (rung_columns > kMaxRungFill * columns) continue;
      bool pitched = true;
      for (size_t k = 1; k < centres.size(); ++k) {
        const double pitch = centres[k] - centres[k - 1];
        pitched = pitched && pitch >= kMinRungPitchM && pitch <= max_pitch_m;
      }
      if (!pitched) continue;
      f.found = true;
      f.rungs = static_cast<int>(centres.size());
      f.t_lo = t0 + rails[a].r0 * cell_m;
      f.t_hi = t0 + (rails[b].r1 - 1) * cell_m;
      // Along the rails the ladder spans the columns either rail covers.
      int c_lo = columns, c_hi = -1;
      for (const Rail& rail : {rails[a], rails[b]})
        for (int q = rail.r0; q < rail.r1; ++q)
          for (int c = 0; c < columns; ++c)
            if (grid[q * columns + c]) c_lo = std::min(c_lo, c), c_hi = std::max(c_hi, c);
      f.s_lo = s0 + c_lo * cell_m;
      f.s_hi = s0 + c_hi * cell_m;
      // How unevenly the rails' rows are filled: a blurred or bent rail spreads over more.
      f.spread_m = 0.25 * ((rails[a].r1 - rails[a].r0) + (rails[b].r1 - rails[b].r0)) * cell_m;
    }
  }
  return f;
}

}  // namespace

LadderFit FitLadder(const Piece& piece, double cell_m, int min_rungs, double max_pitch_m,
                    double min_gap_m, double max_gap_m) {
  if (piece.pts.size() < 3) return {};
  // The rails' direction: paint joined to the ladder (lane lines running into
  // it) turns the piece's principal axes, so the direction is searched for, in
  // 1 degree steps: the one along which a single cell-wide row holds the most
  // cells is the longest straight line's, a rail's or (joined) a lane line's,
  // which runs along the rungs.
  Eigen::Vector2d best_dir(1, 0);
  int best_count = -1;
  std::vector<int> bins;
  std::vector<Eigen::Vector2d> offsets;  // the cells about the centre, once
  offsets.reserve(piece.pts.size());
  for (const auto& p : piece.pts) offsets.push_back(p - piece.centre);
  std::vector<double> across(offsets.size());
  for (int deg = 0; deg < 180; ++deg) {
    const double a = deg * kPi / 180.0;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a)), normal(-dir.y(), dir.x());
    double lo = 1e18, hi = -1e18;
    for (size_t i = 0; i < offsets.size(); ++i) {
      const double t = offsets[i].dot(normal);
      across[i] = t;
      lo = std::min(lo, t), hi = std::max(hi, t);
    }
    bins.assign(static_cast<size_t>((hi - lo) / cell_m) + 1, 0);
    for (const double t : across) ++bins[static_cast<size_t>((t - lo) / cell_m)];
    const int count = *std::max_element(bins.begin(), bins.end());
    if (count > best_count) best_count = count, best_dir = dir;
  }
  const Eigen::Vector2d other(-best_dir.y(), best_dir.x());
  const LadderFit a =
      FitOriented(piece, best_dir, cell_m, min_rungs, max_pitch_m, min_gap_m, max_gap_m);
  const LadderFit b =
      FitOriented(piece, other, cell_m, min_rungs, max_pitch_m, min_gap_m, max_gap_m);
  if (a.found && (!b.found || a.rungs >= b.rungs)) return a;
  return b;
}

std::vector<RawElement> FindLadderCrossings(std::vector<Piece>& pieces, const BevGrid& grid,
                                            const ExtractionOptions& o, double noise) {
  std::vector<RawElement> out;
  for (Piece& p : pieces) {
    // Lane lines, dashes and zebras' stripes are no ladder and are not searched.
    if (p.in_crossing || p.length < kMinLadderSideM || p.width < kMinLadderFillWidthM ||
        ExtentAcross(p) < kMinLadderSideM)
      continue;
    const LadderFit f =
        FitLadder(p, grid.cell_m, o.crossing_min_stripes, o.crossing_max_stripe_pitch_m);
    if (!f.found) continue;
    p.in_crossing = true;
    // Cell centres lie half a cell inside the paint; scored as a zebra, by its rungs.
    const double h = 0.5 * grid.cell_m;
    out.push_back(CrossingElement(p.centre, f.along, f.s_lo - h, f.s_hi + h, f.across, f.t_lo - h,
                                  f.t_hi + h, f.rungs, p.mean_contrast, noise, f.spread_m));
  }
  return out;
}

}  // namespace mapunc::mapping
