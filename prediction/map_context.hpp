// The map prepared for prediction, once per map (not per agent): every vertex
// moved from the map's ego frame into the global frame with its full 2x2
// covariance rotated by the map's ego yaw; lanes (centerlines, derived from
// neighbouring dividers/boundaries when the map has none) linked into a graph;
// road boundaries indexed on a raster so a point finds the few boundary
// segments near it in O(1): per cell the nearest segment and the few that pass
// close (for crossing tests).
//
// With use_map_uncertainty = false every covariance is zero from here on and
// nothing else changes (the paper's "without uncertainty" ablation).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/map_types.hpp"
#include "prediction/predictor_options.hpp"
#include "prediction/spread_transform.hpp"

namespace mapunc::prediction {

/// A map point with its covariance, in the frame of the container.
struct UncertainPoint {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Cov2 cov;
};

struct Lane {
  uint32_t element_id = 0;
  double confidence = 1.0;  // detection score x class probability
  bool derived = false;     // built from dividers/boundaries
  std::vector<UncertainPoint> pts;
  std::vector<double> s;        // cumulative arc length at each point
  std::vector<int> successors;  // lanes whose start continues this lane's end
  Eigen::Vector2d lo, hi;       // bounding box
  double Length() const { return s.empty() ? 0.0 : s.back(); }
};

struct BoundarySegment {
  Eigen::Vector2d a, b;
  Cov2 ca, cb;
  double confidence = 1.0;  // probability that this really is a road boundary
  int element = 0;          // which boundary element (segments of one element are consecutive)
  // Precomputed once per map for the per-station queries.
  Eigen::Vector2d unit = Eigen::Vector2d(1.0, 0.0);  // (b - a) / |b - a|
  double length = 0.0;
  double var_n_a = 0.0, var_n_b = 0.0;  // variance along the normal at a and b (m^2)
};

/// Fills the precomputed fields of a segment from a, b, ca, cb.
void PrepareSegment(BoundarySegment* s);

struct MapContextCounters {
  int elements = 0;
  int rejected_non_finite = 0;  // elements with a NaN/inf coordinate or scale
  int degenerate = 0;           // fewer than two distinct vertices
  int derived_centerlines = 0;
};

class MapContext {
 public:
  MapContext() = default;
  /// Prepares `map` (in the ego frame of map.ego_pose).
  static MapContext Build(const VectorMap& map, const PredictorOptions& options);

  bool HasMap() const { return has_map_; }
  int64_t stamp_ns() const { return stamp_ns_; }
  const std::vector<Lane>& lanes() const { return lanes_; }
  const std::vector<BoundarySegment>& segments() const { return segments_; }
  const MapContextCounters& counters() const { return counters_; }
  /// The raster cell holding global point p (null outside the raster).
  struct Cell {
    int nearest = -1;  // the segment nearest to the cell centre, if within kNearReachM
    int close_first = 0, close_last = 0;  // its close segments: CloseTo(cell)
  };
  /// Segment indices, a view into the raster's flat list.
  struct SegmentRange {
    const int* first = nullptr;
    const int* last = nullptr;
    const int* begin() const { return first; }
    const int* end() const { return last; }
  };
  /// Every segment within kCloseReachM of the cell, in index order.
  SegmentRange CloseTo(const Cell& cell) const {
    return {close_.data() + cell.close_first, close_.data() + cell.close_last};
  }
  static constexpr double kNearReachM = 3.0;
  static constexpr double kCloseReachM = 1.0;
  const Cell* CellAt(const Eigen::Vector2d& p) const;

 private:
  void BuildRaster();
  void LinkLanes(double connect_distance_m);

  bool has_map_ = false;
  int64_t stamp_ns_ = 0;
  std::vector<Lane> lanes_;
  std::vector<BoundarySegment> segments_;
  MapContextCounters counters_;
  // Raster of boundary segment lists.
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double cell_m_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<Cell> cells_;
  std::vector<int> close_;  // every cell's close list, one after the other
};

/// Builds the lane polyline (arc length, bounding box) from points.
Lane MakeLane(std::vector<UncertainPoint> pts, uint32_t id, double confidence, bool derived);

/// Centerlines midway between neighbouring dividers/boundaries that are a lane
/// width apart; each midpoint's covariance is (C_a + C_b) / 4. Returned in both
/// directions (travel direction is unknown from the markings).
std::vector<Lane> DeriveCenterlines(const std::vector<Lane>& lines, double min_width_m,
                                    double max_width_m);

}  // namespace mapunc::prediction
