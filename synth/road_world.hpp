// The procedural world of one generated scene: a main road built from
// straight, curved and intersection pieces, cross roads at intersections,
// lanes with their centrelines, painted markings, crossings, sidewalks,
// buildings and street lights. Everything is in the drive's global metric
// frame (x east, y north); the map expansion and the renderer read it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "common/polyline.hpp"
#include "synth/rng.hpp"

namespace mapunc::synth {

using Vec2 = Eigen::Vector2d;

/// One piece of a lane centreline in the devkit's arcline form: a straight
/// piece ('S') or a circular arc turning left ('L') or right ('R').
struct ArcPiece {
  Pose2 start;
  Pose2 end;
  char kind = 'S';
  double radius_m = 0.0;  // arcs only
  double length_m = 0.0;
};

enum class Paint { kWhite, kYellow };

/// A painted line: polyline, stroke width, colour and dash pattern (solid when dash_on_m == 0).
struct Marking {
  std::vector<Vec2> line;
  double width_m = 0.12;
  Paint paint = Paint::kWhite;
  double dash_on_m = 0.0;
  double dash_off_m = 0.0;
};

/// A lane or a lane connector (inside an intersection).
struct Lane {
  std::string name;  // stable, unique: token seed
  bool connector = false;
  std::vector<Vec2> center;       // dense centreline in driving direction
  std::vector<Vec2> left, right;  // boundaries (same sample count as center)
  std::vector<ArcPiece> arcs;
  std::string left_type = "NIL", right_type = "NIL";  // divider segment types
  double width_m = 3.5;
  int road = -1;       // index of the road this lane belongs to (-1 connector)
  int piece = -1;      // piece index on that road
  int direction = +1;  // +1 along the road reference, -1 against it
  int index = 0;       // 0 = innermost lane of its direction
  int segment = -1;    // road segment polygon index
  int left_neighbor = -1, right_neighbor = -1;  // same-direction lanes of the same piece
  std::vector<int> outgoing, incoming;
  // Lanes that end at a junction: where traffic stops (metres before the
  // lane's end; < 0: no stop line) and which junction lies ahead.
  double stop_offset_m = -1.0;
  int junction_ahead = -1;
  bool main_road_priority = false;  // may enter without stopping
};

struct RoadSegment {
  std::vector<Vec2> polygon;
  bool intersection = false;
};

struct Divider {
  std::vector<Vec2> line;
  bool road_divider = false;  // true: between opposite directions
  std::string segment_type;   // lane dividers: e.g. SINGLE_DASHED_WHITE
  int segment = -1;
};

struct Crossing {
  std::array<Vec2, 4> corners;  // quad; stripes run along corners[0]->corners[1]
  int segment = -1;
  bool ladder = false;  // painted as a ladder (two rails across the road, rungs between)
};

struct StopLine {
  std::array<Vec2, 4> corners;
  int crossing = -1;  // crossing it guards; -1: a plain stop line (STOP_SIGN)
};

struct Box {
  Pose2 pose;  // footprint centre and heading
  double length_m = 1.0, width_m = 1.0, height_m = 1.0;
  std::array<unsigned char, 3> bgr{128, 128, 128};
};

/// A place where vehicles must stop and may only enter when the box is free.
struct Junction {
  std::vector<Vec2> polygon;
  Vec2 center = Vec2::Zero();
  double radius_m = 10.0;
  bool all_way_stop = false;
};

/// One sidewalk line pedestrians walk along (centre of a walkway band).
struct Footpath {
  std::vector<Vec2> line;
};

/// The outer edge of a road piece's asphalt on one side (where its kerb starts).
struct RoadEdge {
  std::vector<Vec2> line;  // along the piece's reference direction
  int side = +1;           // +1 left of the reference (outward = left normal), -1 right
  bool walkway = false;    // a sidewalk lies beyond the kerb (else a grass verge)
  bool junction = false;   // the edge of a junction box (arm mouths cut it)
};

/// What the real roads show and the plain generated world does not (synth/realism.hpp adds
/// them): ground materials over kerbs and verges, trees, shadows, repairs over the paint.
enum class Material { kFlushKerb, kGravel, kDryGrass, kPavement, kLotAsphalt, kKerbBlackPaint };

struct Surface {
  std::vector<Vec2> polygon;
  Material material = Material::kFlushKerb;
};

struct Tree {
  Vec2 position = Vec2::Zero();
  double crown_radius_m = 2.5, crown_bottom_m = 2.5, crown_top_m = 7.0;
};

/// A repair in the asphalt drawn over the paint: a patch (polygon) or a sealed crack (line).
struct Repair {
  std::vector<Vec2> points;
  bool line = false;     // a sealed crack of width_m, else a filled patch
  double width_m = 0.0;  // lines only
  int shade = 0;         // added to the asphalt grey: < 0 fresh (darker), > 0 old (lighter)
};

struct World {
  std::string name;
  std::vector<RoadSegment> segments;
  std::vector<Lane> lanes;
  std::vector<Divider> dividers;
  std::vector<Marking> markings;
  std::vector<Crossing> crossings;
  std::vector<StopLine> stop_lines;
  std::vector<std::vector<Vec2>> walkways;
  std::vector<std::vector<Vec2>> kerbs;  // kerb-stone bands (polygons)
  std::vector<std::vector<Vec2>> grass;  // verge polygons (beyond kerb, no sidewalk)
  std::vector<Box> buildings;
  std::vector<Vec2> street_lights;
  std::vector<Junction> junctions;
  std::vector<Footpath> footpaths;
  std::vector<std::array<Vec2, 2>> parking_slots;  // curb-side slot centre + direction
  std::vector<RoadEdge> road_edges;
  // Added by synth/realism.hpp (empty in the plain world):
  std::vector<Surface> surfaces;  // drawn over kerbs and verges, under asphalt
  std::vector<Tree> trees;
  std::vector<std::vector<Vec2>> shadows;          // ground polygons in the sun's shadow
  std::vector<Repair> repairs;                     // over the paint
  std::vector<std::vector<Vec2>> carpark_areas;    // lots without lane lines (map: carpark_area)
  std::vector<std::array<Vec2, 2>> carpark_slots;  // bay centre + direction (rows of bays)
  // Main road reference line (dense, from its start) and where pedestrians walk
  // beside it: lateral offsets of the sidewalk centre lines (0: no sidewalk).
  std::vector<Vec2> main_reference;
  double walk_offset_left = 0.0, walk_offset_right = 0.0;
  std::vector<double> crossing_s;  // reference arc length of each main-road crossing centre
  int ego_lane = -1;               // first lane of the ego route
  Vec2 min_xy = Vec2::Zero(), max_xy = Vec2::Zero();  // extent of all geometry
  std::string description;  // e.g. "straight and curved road, 4-way intersection"
};

struct WorldOptions {
  Vec2 origin = Vec2(600.0, 600.0);  // start of the main road in the global frame
  double route_length_m = 250.0;     // distance the ego may drive
  // Least chance that a road side has a parking shoulder (the plain world: 0.6-0.7 on the
  // main road, 0.4 on arms; a higher floor parks cars along more kerbs).
  double parking_shoulder_chance = 0.0;
};

/// Builds a scene world from a random stream.
World GenerateWorld(Rng& rng, const WorldOptions& options);

/// Dense polyline helpers shared by the traffic model and the writers.
using mapunc::PolylineLength;  // open lines here
/// Point and heading at arc length s (clamped) along a polyline.
Pose2 PolylinePose(const std::vector<Vec2>& line, double s);
/// Offsets a polyline sideways (positive = left of its direction).
std::vector<Vec2> OffsetPolyline(const std::vector<Vec2>& line, double offset);
bool PointInPolygon(const std::vector<Vec2>& poly, const Vec2& p);

}  // namespace mapunc::synth
