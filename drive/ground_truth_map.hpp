// Ground-truth vector map around an ego pose, following MapTR's
// VectorizedLocalMap convention (nuScenes map expansion -> ego-frame polylines):
//   * divider:      road_divider + lane_divider lines, clipped to the range;
//                   a line leaving and re-entering gives several elements.
//   * ped_crossing: rings of the union of the crossing polygons clipped to the
//                   range (MapTR intersects them with the range enlarged by
//                   0.2 m, which keeps them whole): closed polygons, exteriors
//                   clockwise, holes counter-clockwise.
//   * boundary:     outline (exteriors clockwise, holes counter-clockwise) of
//                   the union of road_segment and lane polygons clipped to the
//                   range, then intersected with the range shrunk by 0.2 m —
//                   which drops the artificial edges along the range border.
//   * centerline:   centrelines of the lanes and lane_connectors whose polygon
//                   meets the range (devkit discretisation at
//                   centerline_resolution_m), clipped to the range, chained
//                   through connectivity into every root-to-leaf path and
//                   simplified with a 0.2 m tolerance (MapTRv2's
//                   union_centerline).
// Invalid (self-intersecting) polygons are skipped, as MapTR does.
// Each element is resampled to num_vertices points evenly spaced along its
// length (open: both ends included; closed: V distinct points starting at
// the first ring vertex, the last joining the first), in the ego frame (x
// forward, y left), with b = 0, a one-hot class probability and score 1.
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "common/map_types.hpp"
#include "drive/map_expansion.hpp"

namespace mapunc::drive {

struct GtOptions {
  double range_x_m = 60.0;  // longitudinal extent, centred on the ego
  double range_y_m = 30.0;  // lateral extent, centred on the ego
  int num_vertices = 20;    // V
  bool include_divider = true;
  bool include_ped_crossing = true;
  bool include_boundary = true;
  bool include_centerline = true;
  double centerline_resolution_m = 0.5;  // devkit discretisation step for centrelines
  double min_length_m = 0.0;             // drop open elements shorter than this
  int max_centerline_paths = 512;        // bound on root-to-leaf paths (dense junctions)
};

/// The ground-truth elements within the range around `ego_global` (the ego
/// frame's pose in the map frame), in the ego frame. Element ids are 1..N in
/// output order (class order, then map order). Deterministic.
std::vector<MapElement> ExtractGroundTruth(const MapExpansion& map, const Pose2& ego_global,
                                           const GtOptions& options = GtOptions());

/// The same as a VectorMap stamped `stamp_ns` (producer "ground_truth").
VectorMap ExtractGroundTruthMap(const MapExpansion& map, const Pose2& ego_global, int64_t stamp_ns,
                                const GtOptions& options = GtOptions());

/// Resamples a polyline to n points evenly spaced along its length (both ends
/// included); a degenerate line gives n copies of its first point.
std::vector<Eigen::Vector2d> ResampleOpen(const std::vector<Eigen::Vector2d>& line, int n);
/// Resamples a closed ring (given open: last != first) to n distinct points
/// evenly spaced along its perimeter, starting at ring[0].
std::vector<Eigen::Vector2d> ResampleClosed(const std::vector<Eigen::Vector2d>& ring, int n);

}  // namespace mapunc::drive
