// The Laplace scale model: b per vertex and axis from where the evidence came
// from and how good it was. Everything is summed as covariance (sigma^2 =
// 2 b^2 for a Laplace), then b_j = sqrt((S Sigma S)_jj / 2):
//
//  1. Geometry of the camera that saw the vertex's cell (GroundLookup):
//     pixel noise s_px^2 (J^T J)^-1, with s_px = pixel_noise_px * decode
//     reduction * max(1, snr_reference / snr) (an edge/ridge is localised to a
//     fraction of a pixel that grows as contrast over noise falls: night,
//     rain), plus camera pose uncertainty (tilt, yaw, height) propagated
//     through the ground intersection. Grows ~ d^2 along the viewing ray.
//     With along_geometry off, only its part across an open line counts.
//  2. Evidence spread: the mean absolute deviation m of the evidence about the
//     fitted line is the Laplace ML scale; it acts along the line's normal
//     (2 m^2 n n^T), plus the cell quantisation cell^2 / 12.
//  3. Position along the line: an end fixed by the range edge is exact, an end
//     where the evidence stops is uncertain by end_b_m; vertex k at fraction t
//     inherits (1 - t) b_start + t b_end along the tangent (the ground truth
//     is resampled evenly between its own ends), at least along_floor_b_m.
//     Dividers add piece_b_per_m x their length for an unseen road-piece end,
//     growing from an anchored end (range edge, or at a zebra) to the free
//     one (alike along the line when both are free); with both ends anchored,
//     anchored_piece_b_per_m x their length beyond piece_free_length_m.
//     Crossings add crossing_extent_b_m along their long axis (where they end
//     across the road).
//  4. Missing evidence: b grows by gap_b_per_m per metre of distance to the
//     nearest evidence where the line is extrapolated beyond its last
//     evidence, and by a quarter of that where it is interpolated between
//     evidence on both sides (a smooth line deviates from its chord ~ L^2);
//     an extrapolated vertex in ground no camera saw gets a quarter of
//     unobserved_b_m. Both act across the line only (along it the ends, 3.,
//     say where its vertices fall).
//  The measured part (1-3) is scaled by calibration factors (CalibrationScale:
//  along open lines, across dividers, across boundaries, crossings) fitted on
//  drives other than the one scored (docs/mapper.md); the missing-evidence
//  part (4) is not: the factors say how well what was seen is localised, and
//  a line carried across metres of nothing is no surer for sharp paint
//  elsewhere (a factor of 0.042 once made a vertex interpolated over 10 m as
//  sure as a measured one).
#pragma once

#include <Eigen/Core>

#include "mapping/bev_image.hpp"
#include "mapping/element_extraction.hpp"
#include "mapping/ground_lookup.hpp"
#include "mapping/mapper_options.hpp"

namespace mapunc::mapping {

struct VertexContext {
  Eigen::Vector2d position{0, 0};   // ego frame
  Eigen::Vector2d tangent{1, 0};    // unit
  double t = 0.0;                   // fraction along the element (0 start, 1 end)
  double gap_m = 0.0;               // distance to the nearest evidence
  bool extrapolated = false;        // beyond the last evidence (else between evidence)
  Eigen::Vector2d long_axis{1, 0};  // closed elements: the long axis (AxesOf: longest edge)
};

/// A vertex's covariance (m^2, ego axes, before calibration) in two parts:
/// what the evidence's localisation says (1-3: calibrated) and what missing
/// evidence adds (4: gaps, unobserved ground; not calibrated).
struct VertexCovarianceParts {
  Eigen::Matrix2d measured = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d missing = Eigen::Matrix2d::Zero();
};
VertexCovarianceParts VertexCovarianceSplit(const GroundLookup& lookup, const BevImage& bev,
                                            const RawElement& element, const VertexContext& vertex,
                                            const UncertaintyOptions& options);

/// Covariance (m^2, ego axes, before calibration) of one vertex: both parts summed.
Eigen::Matrix2d VertexCovariance(const GroundLookup& lookup, const BevImage& bev,
                                 const RawElement& element, const VertexContext& vertex,
                                 const UncertaintyOptions& options);

/// The calibration factors as a linear map S on a vertex's error (the covariance becomes
/// S Sigma S): along and across an open line (across a boundary its own factor: its edge
/// localises differently from paint), isotropic for closed polygons.
Eigen::Matrix2d CalibrationScale(const RawElement& element, const Eigen::Vector2d& tangent,
                                 const UncertaintyOptions& options);

/// S measured S + missing: the calibration scales the measured part only.
Eigen::Matrix2d CalibratedCovariance(const VertexCovarianceParts& parts,
                                     const Eigen::Matrix2d& scale);

/// b per axis from a (calibrated) covariance, clamped to [min_b_m, max_b_m].
Eigen::Vector2d ScaleFromCovariance(const Eigen::Matrix2d& cov, const UncertaintyOptions& options);

}  // namespace mapunc::mapping
