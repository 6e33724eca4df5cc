// The nuScenes map expansion (maps/expansion/<location>.json), as the devkit's
// NuScenesMap reads it: geometry layers (node, line, polygon with holes),
// semantic layers referring to them, lane centrelines as arcline paths, and
// lane connectivity. Only the layers mapunc uses are indexed; other layers
// (walkway, stop_line, traffic_light, ...) are ignored when present.
// Coordinates are the global (map) frame of the drive, metres.
#pragma once

#include <Eigen/Core>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/geometry.hpp"

namespace mapunc::drive {

using Polyline2 = std::vector<Eigen::Vector2d>;

/// A polygon record resolved to coordinates (rings are open: last != first).
struct MapPolygon {
  std::string token;
  Polyline2 exterior;
  std::vector<Polyline2> holes;
};

/// A line record resolved to coordinates.
struct MapLine {
  std::string token;
  Polyline2 points;
};

/// One arcline_path_3 piece: up to three constant-curvature segments joining
/// start_pose to end_pose. shape is three letters from {L, S, R} ("LSR", "RSR",
/// "LRL", ...), radius in metres, segment_length the three lengths in metres.
struct ArclinePath {
  Pose2 start_pose;
  Pose2 end_pose;
  std::string shape;
  double radius = 0.0;
  double segment_length[3] = {0.0, 0.0, 0.0};

  double Length() const { return segment_length[0] + segment_length[1] + segment_length[2]; }
};

/// A lane or a lane_connector.
struct MapLane {
  std::string token;
  bool is_connector = false;          // from the lane_connector layer
  int polygon = -1;                   // index into MapExpansion::polygons(), -1 if none
  std::vector<ArclinePath> arcline;   // its centreline (may be empty)
  std::vector<std::string> incoming;  // connectivity: lanes / connectors before this one
  std::vector<std::string> outgoing;  // connectivity: lanes / connectors after this one
};

/// Discretises one arcline path exactly as nuscenes-devkit's
/// arcline_path_utils.discretize(path, resolution_meters): n = max(ceil(L/res)
/// + 1.5, 2) evenly spaced poses (x, y, yaw) including both ends.
std::vector<Pose2> DiscretizeArclinePath(const ArclinePath& path, double resolution_m);
/// discretize_lane: the concatenation of each path's discretisation.
std::vector<Pose2> DiscretizeLane(const std::vector<ArclinePath>& paths, double resolution_m);
/// Pose at a distance along a path (devkit pose_at_length), clamped to [0, L].
Pose2 ArclinePoseAtLength(const ArclinePath& path, double s_m);

class MapExpansion {
 public:
  /// Reads one expansion file. Throws DriveError naming the file and what is
  /// wrong (unreadable, malformed JSON, missing layer, dangling token).
  static MapExpansion Load(const std::string& path);

  const std::string& path() const { return path_; }
  const std::string& version() const { return version_; }
  /// canvas_edge: the map's extent in metres (width, height).
  Eigen::Vector2d canvas_edge() const { return canvas_edge_; }

  const std::vector<MapPolygon>& polygons() const { return polygons_; }
  const std::vector<MapLine>& lines() const { return lines_; }
  const std::vector<MapLane>& lanes() const { return lanes_; }  // lanes then connectors

  // Semantic layers as indices into polygons() / lines().
  const std::vector<int>& road_segments() const { return road_segments_; }
  const std::vector<int>& lane_polygons() const { return lane_polygons_; }  // lane layer only
  const std::vector<int>& ped_crossings() const { return ped_crossings_; }
  const std::vector<int>& drivable_areas() const { return drivable_areas_; }  // all their polygons
  const std::vector<int>& road_dividers() const { return road_dividers_; }
  const std::vector<int>& lane_dividers() const { return lane_dividers_; }

  /// Index into lanes() of a lane / connector token, or -1.
  int FindLane(const std::string& token) const;

  /// Axis-aligned bounds of a polygon / line, cached at load (min x, min y, max x, max y).
  const Eigen::Vector4d& PolygonBounds(int index) const { return polygon_bounds_[index]; }
  const Eigen::Vector4d& LineBounds(int index) const { return line_bounds_[index]; }
  /// Bounds of a lane's discretised centreline at the given resolution (computed at load at 1 m
  /// and padded by 1 m).
  const Eigen::Vector4d& LaneBounds(int index) const { return lane_bounds_[index]; }

 private:
  std::string path_;
  std::string version_;
  Eigen::Vector2d canvas_edge_ = Eigen::Vector2d::Zero();
  std::vector<MapPolygon> polygons_;
  std::vector<MapLine> lines_;
  std::vector<MapLane> lanes_;
  std::vector<int> road_segments_, lane_polygons_, ped_crossings_, drivable_areas_;
  std::vector<int> road_dividers_, lane_dividers_;
  std::unordered_map<std::string, int> lane_index_;
  std::vector<Eigen::Vector4d> polygon_bounds_, line_bounds_, lane_bounds_;
};

}  // namespace mapunc::drive
