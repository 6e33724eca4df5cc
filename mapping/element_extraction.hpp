// Element extraction on the BEV image: painted lane dividers (thin bright
// lines on dark asphalt, dashes joined along their direction), zebra
// crossings (clusters of parallel stripes -> closed polygons), road
// boundaries (the edge of the asphalt region around the ego against brighter
// or textured kerb/sidewalk/grass), and optional centerlines between
// neighbouring dividers/boundaries.
//
// The result is a dense ordered polyline per element with, per point, how far
// it is from supporting evidence, plus the spread of the evidence around the
// fitted line; vectorization and the b model turn these into V vertices.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "common/map_types.hpp"
#include "common/polyline.hpp"
#include "mapping/bev_grid.hpp"
#include "mapping/bev_image.hpp"
#include "mapping/mapper_options.hpp"

namespace mapunc::mapping {

/// How an end of an open element was determined.
enum class EndKind {
  kEvidence,    // the evidence ends here inside the range (position along the line uncertain)
  kRangeEdge,   // clipped at the range edge (as the ground truth is)
  kExtended,    // extrapolated without evidence to the range edge
  kVisible,     // a solid line's paint stops here with seen ground beyond (the line ends)
  kAtCrossing,  // a divider ending at a zebra's edge (cut there or continued to it)
};

struct RawElement {
  MapClass cls = MapClass::kDivider;
  bool closed = false;
  std::vector<Eigen::Vector2d> line;  // ordered points in the ego frame (closed: not repeated)
  std::vector<double> gap_m;          // per point: distance to the nearest supporting evidence
  double spread_m = 0.0;              // mean absolute deviation of evidence about the line
  double contrast = 0.0;              // mean evidence contrast (0-255)
  double snr = 0.0;                   // contrast over the BEV noise level
  double quality = 0.0;               // [0, 1], drives the score and class confidence
  // Dividers: how much brighter the evidence is than the ground on its darker
  // side (grey levels; a painted line has asphalt on both sides).
  double side_contrast = 0.0;
  // Road-region outlines: the brightness step across the edge over the
  // region's threshold (EdgeStep). 0: not measured (paint, kerb stones).
  double edge_step = 0.0;
  EndKind start = EndKind::kEvidence;
  EndKind end = EndKind::kEvidence;
  // Arc length at each end continued beyond the last evidence (extrapolated);
  // gaps in between are interpolated between evidence on both sides.
  double extrap_start_m = 0.0;
  double extrap_end_m = 0.0;
  // Crossings: how far they were grown along their long axis to the kerbs
  // beyond their found stripes (both ends), and how many of those two ends
  // found no kerb within reach (GrowCrossingsToBoundaries).
  double grown_m = 0.0;
  int open_ends = 0;
};

struct ExtractionDebug {
  double marking_threshold = 0.0;
  double noise_level = 0.0;
  double asphalt_level = 0.0;
  int pieces = 0;
};

/// Where one road piece ends and the next begins (ego frame): every divider
/// crossing the road's cross-section at `point` is cut there.
struct RoadCut {
  Eigen::Vector2d point;  // on the line where the cut was found
  Eigen::Vector2d dir;    // the road's direction there (unit)
  // Seen on two lines, or on the only dashed line there, or a bend: a frame
  // alone makes only these.
  bool corroborated = true;
};

/// Decides which road-piece cuts are made, given those this frame's evidence
/// found (e.g. a memory over frames); without one, the frame's own are made.
using RoadCutChooser = std::function<std::vector<RoadCut>(std::vector<RoadCut> found)>;

/// Extracts the elements of one BEV image.
std::vector<RawElement> ExtractElements(const BevImage& bev, const BevGrid& grid,
                                        const ExtractionOptions& options,
                                        const RoadCutChooser& choose_cuts = nullptr,
                                        ExtractionDebug* debug = nullptr);

/// Polyline helpers (shared with vectorization and tests).
using mapunc::PolylineLength;
/// Reverses an open element: points, gaps, end kinds and extrapolated lengths.
void ReverseElement(RawElement* e);
/// Appends to `out` the runs of `e`'s points not marked in `drop` (one flag per
/// point) that are at least `min_length_m` long; ends made by the split become
/// `cut_end` with nothing extrapolated.
void SplitWhereMarked(const RawElement& e, const std::vector<char>& drop, EndKind cut_end,
                      double min_length_m, std::vector<RawElement>* out);
/// `n` points evenly spaced along the polyline by arc length; for a closed
/// ring the last point equals the first (as MapTR samples polygons).
std::vector<Eigen::Vector2d> ResampleEvenly(const std::vector<Eigen::Vector2d>& line, bool closed,
                                            int n, std::vector<double>* arc_of_point = nullptr);

}  // namespace mapunc::mapping
