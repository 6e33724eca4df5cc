#include "mapping/element_extraction.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mapping/boundary_detection.hpp"
#include "mapping/centerline_detection.hpp"
#include "mapping/corner_joining.hpp"
#include "mapping/crossing_cuts.hpp"
#include "mapping/crossing_detection.hpp"
#include "mapping/dash_splits.hpp"
#include "mapping/divider_detection.hpp"
#include "mapping/illumination_gain.hpp"
#include "mapping/kerb_lines.hpp"
#include "mapping/ladder_crossings.hpp"
#include "mapping/line_extension.hpp"
#include "mapping/line_suppression.hpp"
#include "mapping/marking_pieces.hpp"
#include "mapping/radial_lines.hpp"
#include "mapping/texture_noise.hpp"

namespace mapunc::mapping {
namespace {

// Noise and detection threshold of a top-hat.
struct MarkingLevels {
  double noise = 1.0;
  double threshold = 0.0;
};

MarkingLevels LevelsOf(const cv::Mat& tophat, const cv::Mat& observed, double marking_contrast) {
  // Noise level (robust: median absolute value over seen cells).
  std::vector<double> th;
  th.reserve(tophat.total() / 5);
  for (size_t i = 0; i < tophat.total(); i += 5)
    if (observed.data[i]) th.push_back(tophat.data[i]);
  MarkingLevels l;
  l.noise = std::max(1.0, 1.4826 * Median(th));
  std::sort(th.begin(), th.end());
  const double p995 = th.empty() ? 0.0 : th[static_cast<size_t>(0.995 * (th.size() - 1))];
  l.threshold = std::max(4.0 * l.noise + 2.0, std::min(marking_contrast, 0.4 * p995));
  return l;
}

// A piece of `scaled` is in a crossing when most of its cells are cells of a crossing's
// piece of `found`.
void MarkCrossingPieces(const std::vector<Piece>& found, const BevGrid& grid,
                        std::vector<Piece>* scaled) {
  cv::Mat in_crossing(grid.rows, grid.cols, CV_8U, cv::Scalar(0));
  auto cell = [&](const Eigen::Vector2d& p, int* r, int* c) {
    const Eigen::Vector2d g = grid.ToGrid(p);
    *r = static_cast<int>(g.x()), *c = static_cast<int>(g.y());
    return *r >= 0 && *c >= 0 && *r < grid.rows && *c < grid.cols;
  };
  int r = 0, c = 0;
  for (const Piece& p : found)
    if (p.in_crossing)
      for (const auto& q : p.pts)
        if (cell(q, &r, &c)) in_crossing.at<uint8_t>(r, c) = 1;
  for (Piece& p : *scaled) {
    size_t inside = 0;
    for (const auto& q : p.pts) inside += cell(q, &r, &c) && in_crossing.at<uint8_t>(r, c);
    p.in_crossing = 2 * inside > p.pts.size();
  }
}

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

  // Asphalt brightness: the background around the ego (its own lane).
  std::vector<double> near;
  const Eigen::Vector2d lo = grid.ToGrid({10.0, 1.5}), hi = grid.ToGrid({-10.0, -1.5});
  for (int r = std::max(0, static_cast<int>(lo.x()));
       r < std::min(grid.rows, static_cast<int>(hi.x())); ++r)
    for (int c = std::max(0, static_cast<int>(lo.y()));
         c < std::min(grid.cols, static_cast<int>(hi.y())); ++c)
      if (bev.observed.at<uint8_t>(r, c)) near.push_back(background.at<uint8_t>(r, c));
  const double asphalt = near.empty() ? fill : Median(near);
  const MarkingLevels raw = LevelsOf(tophat, bev.observed, o.marking_contrast);
  const double noise = raw.noise, threshold = raw.threshold;
  std::vector<Piece> pieces = FindPieces(tophat, bev.observed, threshold, grid);
  std::vector<RawElement> crossings = FindCrossings(pieces, grid, o, noise);
  if (o.ladder_crossings) {
    std::vector<RawElement> ladders = FindLadderCrossings(pieces, grid, o, noise);
    crossings.insert(crossings.end(), ladders.begin(), ladders.end());
  }

  // Lane lines measured under the light of the ego's asphalt (shadows, sunlit patches):
  // their own top-hat, levels and pieces; a piece of a found crossing stays one. Zebras
  // are found on the unscaled top-hat: scaled, the dark ground beside a road (verges,
  // facades' smears) grows zebra-like stripes.
  cv::Mat gain, line_tophat = tophat;
  MarkingLevels lines = raw;
  std::vector<Piece> scaled_pieces;
  if (o.shadow_gain_max > 1.0) {
    gain = IlluminationGain(background, asphalt, o.shadow_gain_max);
    line_tophat = ScaleByGain(tophat, gain);
    lines = LevelsOf(line_tophat, bev.observed, o.marking_contrast);
    scaled_pieces = FindPieces(line_tophat, bev.observed, lines.threshold, grid);
    MarkCrossingPieces(pieces, grid, &scaled_pieces);
  }
  std::vector<RoadCut> piece_cuts;
  PaintTest paint_test{gain, o.two_sided_fraction * lines.threshold};
  std::vector<RawElement> dividers =
      FindDividers(gain.empty() ? pieces : scaled_pieces, gray, bev.observed, grid, o, lines.noise,
                   &piece_cuts, o.paint_joins_paint ? &paint_test : nullptr);
  if (!gain.empty())  // the side contrast was taken on the unscaled gray
    for (RawElement& d : dividers) d.side_contrast *= MeanAlong(gain, d.line, grid);
  if (o.texture_window_m > 0.0) {
    const cv::Mat texture =
        TextureNoise(line_tophat, bev.observed, lines.threshold, o.texture_window_m / grid.cell_m);
    for (RawElement& d : dividers) {
      // The quality's SNR term again, with the noise of the ground around the line.
      const double local = lines.noise * std::max(1.0, MeanAlong(texture, d.line, grid));
      const double global_term = DividerSnrTerm(d.snr);
      d.snr = d.contrast / local;
      if (global_term > 0.0) d.quality *= DividerSnrTerm(d.snr) / global_term;
    }
  }
  if (choose_cuts) {
    piece_cuts = choose_cuts(std::move(piece_cuts));
  } else {
    piece_cuts.erase(std::remove_if(piece_cuts.begin(), piece_cuts.end(),
                                    [](const RoadCut& c) { return !c.corroborated; }),
                     piece_cuts.end());
  }

  // Darker scenes (night) have proportionally smaller steps at the kerb.
  const double road_threshold =
      std::max(3.0 * noise, o.road_contrast * std::clamp(asphalt / 80.0, 0.35, 1.5));
  if (o.crossing_asphalt_factor > 0.0)
    crossings.erase(std::remove_if(crossings.begin(), crossings.end(),
                                   [&](const RawElement& c) {
                                     const double ground = MedianInside(c, background, grid);
                                     return ground >= 0.0 &&
                                            std::abs(ground - asphalt) >
                                                o.crossing_asphalt_factor * road_threshold;
                                   }),
                    crossings.end());
  std::vector<RawElement> region =
      FindBoundaries(background, bev.observed, asphalt, road_threshold, grid, o);
  for (auto& b : region) b.snr = road_threshold / std::max(1.0, noise);
  // Kerb stones found as bright lines are the boundary where they are seen;
  // the region outline fills in elsewhere.
  std::vector<RawElement> boundaries =
      TakeKerbs(&dividers, background, bev.observed, asphalt, road_threshold, grid, o.kerb_inset_m);
  // What is left must be paint: brighter than the asphalt on both sides. A
  // bright line with ground as bright on one side is the edge of a shadow, of
  // a car's or a building's smear, of a patch (the kerbs were taken above).
  dividers.erase(std::remove_if(dividers.begin(), dividers.end(),
                                [&](const RawElement& d) {
                                  return d.side_contrast < o.two_sided_fraction * lines.threshold;
                                }),
                 dividers.end());
  region = TrimAlongKerbs(region, boundaries, o.kerb_trim_m, o.min_boundary_length_m);
  boundaries.insert(boundaries.end(), region.begin(), region.end());
  if (o.radial_reject_m > 0.0) {
    // A painted line along the heading may pass under the rig (the ego changing lanes).
    const double along_heading_rad = o.angle_gates.along_heading_deg * kPi / 180.0;
    auto radial = [&](const RawElement& e) { return PointsAtRig(e.line, o.radial_reject_m); };
    boundaries.erase(std::remove_if(boundaries.begin(), boundaries.end(), radial),
                     boundaries.end());
    dividers.erase(std::remove_if(dividers.begin(), dividers.end(),
                                  [&](const RawElement& e) {
                                    return AngleToHeading(e.line) > along_heading_rad && radial(e);
                                  }),
                   dividers.end());
  }
  // Lines are cut into road pieces once the kerbs are taken from them (a kerb
  // is judged on the whole line).
  dividers =
      CutAtSplits(std::move(dividers), piece_cuts, o.angle_gates.cut_direction_deg * kPi / 180.0);
  // Corners first: the two legs' ends at a junction are then taken, so the kerbs
  // before and after a side road's mouth are not joined straight across it.
  if (o.join_corners) boundaries = JoinCorners(std::move(boundaries));
  boundaries = JoinCollinear(std::move(boundaries), o.boundary_join_gap_m,
                             o.boundary_join_lateral_m, o.angle_gates.line_join_deg * kPi / 180.0);
  // A kerb runs on beyond where it was last seen (parked cars, the limit of
  // the finest camera's range) far more often than it ends: the road the ego
  // is on crosses the whole range. Short pieces are too unsure of direction.
  for (auto& b : boundaries) {
    const double seen = PolylineLength(b.line, false);
    if (seen < o.boundary_min_seen_m) continue;
    ExtendEndsToEdge(&b, grid, o.boundary_extend_m);
    // A line continued from a short piece of evidence is the likelier wrong:
    // ranked by how much of it was seen.
    b.quality *= std::min(1.0, seen / o.well_seen_boundary_m);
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
  boundaries = CutAtCrossings(std::move(boundaries), crossings, o.boundary_crossing_cut_m, 0.0,
                              /*along_only=*/true, EndKind::kEvidence);
  // The kerb now ends at the side road's crossing, the side road's kerb a
  // crossing's depth away: join the corner again, with a wider gap.
  if (o.join_corners) {
    CornerOptions at_mouth;
    at_mouth.max_gap_m = o.crossing_mouth_join_m;
    boundaries = JoinCorners(std::move(boundaries), at_mouth);
  }
  // What is left free at a side road's mouth turns into the side road, whose
  // kerbs are mostly hidden from the ego's road (corner buildings, parked cars).
  if (o.side_road_kerbs)
    TurnKerbsIntoSideRoads(&boundaries, crossings, grid, o.min_boundary_length_m);
  // Boundaries shorter than this after continuing to the range edge are
  // fragments (of smears, cars, shadows), not the road edge.
  boundaries.erase(std::remove_if(boundaries.begin(), boundaries.end(),
                                  [&](const RawElement& b) {
                                    return PolylineLength(b.line, false) < o.min_boundary_final_m;
                                  }),
                   boundaries.end());
  boundaries = SuppressDuplicateLines(std::move(boundaries), MapClass::kBoundary, 1.0, 0.5);
  // The step across a road-region outline, measured again on the line as it is
  // reported: joined across gaps and corners, continued, cut at the zebras.
  for (auto& b : boundaries)
    if (b.edge_step > 0.0)
      b.edge_step =
          EdgeStep(b.line, background, bev.observed, grid, kEdgeStepSideM) / road_threshold;
  if (o.boundary_range_inset_m > 0.0)
    for (auto& b : boundaries) EndAtRangeInset(&b, grid, o.boundary_range_inset_m);
  // Lane paint stops where a zebra's stripes are. Where a crossing is grown to the kerbs
  // its stripes are only supposed (hidden, or too faint), and paint seen there says
  // otherwise: with `cut_at_seen_stripes` the dividers are cut by the stripes found.
  const std::vector<RawElement> seen_stripes = crossings;
  GrowCrossingsToBoundaries(&crossings, boundaries, o.crossing_grow_m);
  dividers =
      CutAtCrossings(std::move(dividers), o.cut_at_seen_stripes ? seen_stripes : crossings,
                     o.crossing_cut_margin_m, o.min_divider_length_m,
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
