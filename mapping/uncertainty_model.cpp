#include "mapping/uncertainty_model.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::mapping {
namespace {

constexpr double kCrossingGrownCapM = 3.0;  // growth beyond the usual gap counted up to this

Eigen::Matrix2d Cov(const float c[3]) {
  Eigen::Matrix2d m;
  m << c[0], c[1], c[1], c[2];
  return m;
}

// How much worse than in a bright, clean image the evidence localises: the
// larger of reference SNR over its SNR and reference contrast over its
// contrast (a dim night image keeps its SNR when the noise dims too, but its
// edges blur into the quantisation of the 8-bit grey levels), in [1, 6].
double DimFactor(const RawElement& e, const UncertaintyOptions& o) {
  // A road-region outline: by its brightness step (a kerb stone found as a
  // bright line is localised by its paint-like edges: as in a clean image).
  if (e.cls == MapClass::kBoundary)
    return e.edge_step > 0.0 ? std::clamp(o.edge_step_reference / e.edge_step, 1.0, 6.0) : 1.0;
  const double snr = e.snr > 0 ? e.snr : o.snr_reference;
  const double contrast = e.contrast > 0 ? e.contrast : o.contrast_reference;
  return std::clamp(std::max(o.snr_reference / snr, o.contrast_reference / contrast), 1.0, 6.0);
}

// Along-line b of an end: where the evidence stops the element may end anywhere
// near; continued to the range edge it usually does reach it (the ground truth
// is clipped there too) unless the road ends first; clipped by the edge, exact.
double EndScale(EndKind kind, const UncertaintyOptions& o) {
  switch (kind) {
    case EndKind::kEvidence:
      return o.end_b_m;
    case EndKind::kExtended:
      return o.extended_end_b_m;
    case EndKind::kVisible:
      return o.visible_end_b_m;
    case EndKind::kAtCrossing:
      return o.crossing_end_b_m;
    case EndKind::kRangeEdge:
      return 0.0;
  }
  return 0.0;
}

bool Anchored(EndKind k) {
  return k == EndKind::kRangeEdge || k == EndKind::kExtended || k == EndKind::kAtCrossing;
}

// Along-line b of a divider at t from an unseen road-piece end: the map has one
// divider per road piece and a piece end on a solid line is invisible, so the
// matched ground truth may be shorter or longer than the line by metres. The
// evaluation pairs vertices by index after resampling both lines, so a length
// mismatch at one end shifts each vertex in proportion to its distance from
// the other end. An anchored end (range edge, continued to it, at a zebra) is
// where the ground truth stops too: with one, the error grows from it to the
// free end, by piece_b_per_m per metre of line. With both anchored, only a
// line longer than a road piece can hold an unseen piece end (measured on the
// calibration drives: |error| 0.14 m on such lines under 20 m, 1.5 m over).
// With both ends free, either may move.
double PieceScale(const RawElement& e, double t, const UncertaintyOptions& o) {
  const double length = PolylineLength(e.line, false);
  const bool start = Anchored(e.start), end = Anchored(e.end);
  if (start && end) return o.anchored_piece_b_per_m * std::max(0.0, length - o.piece_free_length_m);
  const double shape = start == end ? 1.0 : (start ? t : 1.0 - t);
  return o.piece_b_per_m * length * shape;
}

}  // namespace

VertexCovarianceParts VertexCovarianceSplit(const GroundLookup& lookup, const BevImage& bev,
                                            const RawElement& element, const VertexContext& v,
                                            const UncertaintyOptions& o) {
  const BevGrid& grid = lookup.grid();
  const Eigen::Vector2d g = grid.ToGrid(v.position);
  const int r = std::clamp(static_cast<int>(g.x()), 0, grid.rows - 1);
  const int c = std::clamp(static_cast<int>(g.y()), 0, grid.cols - 1);
  const CellGeometry& cell = lookup.Cell(r, c);
  VertexCovarianceParts parts;
  Eigen::Matrix2d& cov = parts.measured;
  Eigen::Matrix2d& missing = parts.missing;
  const Eigen::Vector2d n(-v.tangent.y(), v.tangent.x());

  const bool seen = bev.observed.at<uint8_t>(r, c) != 0;
  const Eigen::Matrix2d across = n * n.transpose();
  if (!seen && v.extrapolated) {
    // Where an unseen line goes on is unknown; that it runs on straight is
    // the likelier part: across it a quarter. (Where it ends is the end's
    // along-line term, 3.)
    const Eigen::Matrix2d shape =
        element.closed ? Eigen::Matrix2d::Identity() : Eigen::Matrix2d(0.0625 * across);
    missing += 2.0 * o.unobserved_b_m * o.unobserved_b_m * shape;
  } else if (cell.best.camera >= 0) {
    // 1. Geometry of the seeing camera.
    const double s_px = o.pixel_noise_px * lookup.reduction() * DimFactor(element, o);
    // The rig's pose prior (body pitch and roll on the suspension, height)
    // is measured, but only on real ego poses: on a drive whose rig never
    // moves the calibration factors shrink it with the rest. Unscaled it
    // joins the part the factors leave alone.
    Eigen::Matrix2d geo = s_px * s_px * Cov(cell.pix_cov);
    if (o.scale_pose_prior)
      geo += Cov(cell.pose_cov);
    else
      missing += Cov(cell.pose_cov);
    // Seen only through the second view (best camera missing): coarser.
    if (bev.camera.at<int8_t>(r, c) != cell.best.camera) geo *= 2.0;
    // With along_geometry off, a point on a line is localised across it only:
    // where along the line a vertex falls is then set by the line's ends (3.),
    // between which the vertices are spread evenly.
    if (element.closed || o.along_geometry)
      cov += geo;
    else
      cov += n.dot(geo * n) * across;
  }
  // 2. Evidence spread about the line, and quantisation. A dim, noisy image
  // (night, rain) shows the evidence's extent less surely than its measured
  // spread suggests: scaled like the pixel noise, by sqrt(snr_reference / snr).
  const double q = grid.cell_m * grid.cell_m / 12.0;
  cov += q * Eigen::Matrix2d::Identity();
  const double spread = element.spread_m * std::sqrt(DimFactor(element, o));
  if (element.closed) {
    cov += 2.0 * spread * spread * Eigen::Matrix2d::Identity();
    // 3. Where a crossing ends across the road: it is grown to the nearest
    // kerb, and its stripes fade towards the ends, so its extent along its
    // long axis is less sure than its edges (measured: |error| along that
    // axis q50 0.2-0.3 m, q90 1.0-1.5 m; across it 0.06 / 0.2-0.3 m).
    // Grown to the kerbs by more than the usual gap between the stripes and
    // a kerb (crossing_grown_free_m), its stripes were hidden there and its
    // end less sure; growing further says no more (measured on the four
    // calibration drives: mean |error| along the axis 0.16-0.24 m grown by
    // 0.5-1.5 m, 1.1 / 1.5 / 1.7 / 1.6 m grown by 2-3 / 3-5 / 5-8 / 8+ m); an
    // end that found no kerb may lie anywhere near.
    const double grown =
        o.crossing_grown_b_per_m *
        std::clamp(element.grown_m - o.crossing_grown_free_m, 0.0, kCrossingGrownCapM);
    const double extent = o.crossing_extent_b_m * o.crossing_extent_b_m + grown * grown +
                          element.open_ends * o.crossing_open_end_b_m * o.crossing_open_end_b_m;
    cov += 2.0 * extent * v.long_axis * v.long_axis.transpose();
  } else {
    cov += 2.0 * spread * spread * n * n.transpose();
    // 3. Along the line, from the ends (at least along_floor_b_m: both the
    // line and its ground truth are resampled between ends found to a cell or so).
    const double b_al = (1.0 - v.t) * EndScale(element.start, o) + v.t * EndScale(element.end, o);
    const double b_piece = element.cls == MapClass::kDivider ? PieceScale(element, v.t, o) : 0.0;
    const double along = b_al * b_al + b_piece * b_piece + o.along_floor_b_m * o.along_floor_b_m;
    cov += 2.0 * along * v.tangent * v.tangent.transpose();
  }
  // 4. Missing evidence: a line continued without evidence drifts sideways
  // (curvature, heading error) in proportion to how far it went; between
  // evidence on both sides a quarter of that. Along an open line the ends
  // (3.) already say where its vertices fall.
  // Not scaled by the calibration factors, which say how well what was seen
  // is localised: a line interpolated across 10 m of nothing is no surer for
  // its paint being sharp where it was seen.
  const double b_gap = (v.extrapolated ? 1.0 : 0.25) * o.gap_b_per_m * v.gap_m;
  if (element.closed)
    missing += 2.0 * b_gap * b_gap * Eigen::Matrix2d::Identity();
  else
    missing += 2.0 * b_gap * b_gap * across;
  return parts;
}

Eigen::Matrix2d VertexCovariance(const GroundLookup& lookup, const BevImage& bev,
                                 const RawElement& element, const VertexContext& v,
                                 const UncertaintyOptions& o) {
  const VertexCovarianceParts p = VertexCovarianceSplit(lookup, bev, element, v, o);
  return p.measured + p.missing;
}

Eigen::Matrix2d CalibratedCovariance(const VertexCovarianceParts& parts,
                                     const Eigen::Matrix2d& scale) {
  return scale * parts.measured * scale + parts.missing;
}

Eigen::Matrix2d CalibrationScale(const RawElement& element, const Eigen::Vector2d& tangent,
                                 const UncertaintyOptions& o) {
  if (element.closed) return o.closed_calibration_factor * Eigen::Matrix2d::Identity();
  const Eigen::Vector2d n(-tangent.y(), tangent.x());
  const double across =
      element.cls == MapClass::kBoundary ? o.boundary_calibration_factor : o.calibration_factor;
  return o.along_calibration_factor * tangent * tangent.transpose() + across * n * n.transpose();
}

Eigen::Vector2d ScaleFromCovariance(const Eigen::Matrix2d& cov, const UncertaintyOptions& o) {
  const double bx = std::sqrt(std::max(0.0, cov(0, 0)) / 2.0);
  const double by = std::sqrt(std::max(0.0, cov(1, 1)) / 2.0);
  return {std::clamp(bx, o.min_b_m, o.max_b_m), std::clamp(by, o.min_b_m, o.max_b_m)};
}

}  // namespace mapunc::mapping
