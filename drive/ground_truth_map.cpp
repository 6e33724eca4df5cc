#include "drive/ground_truth_map.hpp"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/box.hpp>
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/multi_linestring.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <map>
#include <unordered_map>

#include "common/log.hpp"
#include "common/polyline.hpp"
#include "drive/polygon_union.hpp"

namespace mapunc::drive {

namespace bg = boost::geometry;
using BLine = bg::model::linestring<BPoint>;
using BMultiLine = bg::model::multi_linestring<BLine>;
using BBox = bg::model::box<BPoint>;
using BRing = BPolygon::ring_type;

namespace {

// A clipped piece of geometry in the ego frame.
struct Piece {
  std::vector<Eigen::Vector2d> points;  // closed pieces: open ring (last != first)
  bool closed = false;
};

BBox RangeBox(const GtOptions& o, double grow) {
  return BBox(BPoint(-o.range_x_m / 2 - grow, -o.range_y_m / 2 - grow),
              BPoint(o.range_x_m / 2 + grow, o.range_y_m / 2 + grow));
}

// Axis-aligned bounds (global) of the range rotated by the ego yaw.
Eigen::Vector4d GlobalQueryBounds(const Pose2& ego, const GtOptions& o) {
  const double r = 0.5 * std::hypot(o.range_x_m, o.range_y_m) + 0.5;
  return {ego.x - r, ego.y - r, ego.x + r, ego.y + r};
}

bool Overlaps(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  return a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3];
}

BPoint ToEgo(const Pose2& ego, const Eigen::Vector2d& g) {
  const Eigen::Vector2d p = ego.FromParent(g);
  return BPoint(p.x(), p.y());
}

BLine LineToEgo(const Pose2& ego, const Polyline2& pts) {
  BLine l;
  for (const auto& p : pts) l.push_back(ToEgo(ego, p));
  return l;
}

// Polygon (global) -> ego-frame boost polygon, oriented and closed. Empty when invalid.
bool PolygonToEgo(const Pose2& ego, const MapPolygon& poly, BPolygon& out) {
  out.clear();
  for (const auto& p : poly.exterior) out.outer().push_back(ToEgo(ego, p));
  for (const auto& h : poly.holes) {
    BRing r;
    for (const auto& p : h) r.push_back(ToEgo(ego, p));
    out.inners().push_back(std::move(r));
  }
  bg::correct(out);
  return out.outer().size() >= 4 && bg::is_valid(out);
}

std::vector<Eigen::Vector2d> ToEigen(const BLine& l) {
  std::vector<Eigen::Vector2d> v;
  v.reserve(l.size());
  for (const auto& p : l) {
    Eigen::Vector2d q(p.x(), p.y());
    if (v.empty() || (q - v.back()).norm() > 1e-9) v.push_back(q);
  }
  return v;
}

std::vector<Eigen::Vector2d> RingToEigen(const BRing& r) {
  std::vector<Eigen::Vector2d> v = ToEigen(BLine(r.begin(), r.end()));
  if (v.size() > 1 && (v.front() - v.back()).norm() < 1e-9) v.pop_back();
  return v;
}

// Clips a linestring to a box, one Piece per connected part.
void ClipLine(const BLine& line, const BBox& box, std::vector<Piece>& out) {
  BMultiLine parts;
  bg::intersection(box, line, parts);
  for (const BLine& part : parts) {
    Piece p;
    p.points = ToEigen(part);
    if (p.points.size() >= 2) out.push_back(std::move(p));
  }
}

bool Inside(const BBox& b, const BPoint& p) {
  return p.x() > b.min_corner().x() && p.x() < b.max_corner().x() && p.y() > b.min_corner().y() &&
         p.y() < b.max_corner().y();
}

// Clips a closed ring (orientation kept) to a box. A ring wholly inside stays
// one closed piece; otherwise the ring is opened at a vertex outside the box,
// so each part inside is one piece (the linemerge MapTR applies).
void ClipRing(const BRing& ring, const BBox& box, std::vector<Piece>& out) {
  const size_t n = ring.size() > 0 ? ring.size() - 1 : 0;  // closed: last == first
  if (n < 3) return;
  size_t outside = n;
  for (size_t i = 0; i < n; ++i)
    if (!Inside(box, ring[i])) {
      outside = i;
      break;
    }
  if (outside == n) {
    Piece p;
    p.points = RingToEigen(ring);
    p.closed = true;
    if (p.points.size() >= 3) out.push_back(std::move(p));
    return;
  }
  BLine rotated;
  for (size_t k = 0; k <= n; ++k) rotated.push_back(ring[(outside + k) % n]);
  std::vector<Piece> parts;
  ClipLine(rotated, box, parts);
  // Join parts that touch end to start (a ring grazing the box edge).
  std::vector<Piece> merged;
  for (Piece& p : parts) {
    if (!merged.empty() && (merged.back().points.back() - p.points.front()).norm() < 1e-9)
      merged.back().points.insert(merged.back().points.end(), p.points.begin() + 1, p.points.end());
    else
      merged.push_back(std::move(p));
  }
  for (Piece& p : merged) out.push_back(std::move(p));
}

// Union of the valid polygons of some layers, each clipped to the range first.
// Pairwise (a balanced tree of unions) so each union stays small.
BMultiPolygon ClippedUnion(const MapExpansion& map,
                           const std::vector<const std::vector<int>*>& layers, const Pose2& ego,
                           const GtOptions& o) {
  const Eigen::Vector4d q = GlobalQueryBounds(ego, o);
  const BBox range = RangeBox(o, 0.0);
  std::vector<BMultiPolygon> parts;
  for (const std::vector<int>* layer : layers) {
    for (int idx : *layer) {
      if (!Overlaps(map.PolygonBounds(idx), q)) continue;
      BPolygon poly;
      if (!PolygonToEgo(ego, map.polygons()[idx], poly)) continue;  // MapTR skips invalid polygons
      BMultiPolygon clipped;
      try {
        bg::intersection(poly, range, clipped);
      } catch (const std::exception& e) {
        LOG_WARN("gt_map", map.path() << ": polygon " << map.polygons()[idx].token
                                      << " could not be clipped (" << e.what() << "); skipped");
        continue;
      }
      if (!clipped.empty()) parts.push_back(std::move(clipped));
    }
  }
  while (parts.size() > 1) {
    std::vector<BMultiPolygon> next;
    for (size_t i = 0; i + 1 < parts.size(); i += 2) {
      BMultiPolygon merged;
      try {
        merged = UniteChecked(parts[i], parts[i + 1]);
      } catch (const std::exception& e) {
        LOG_WARN("gt_map", map.path()
                               << ": polygons could not be merged (" << e.what()
                               << "); one part dropped near (" << ego.x << ", " << ego.y << ")");
        merged = parts[i];
      }
      next.push_back(std::move(merged));
    }
    if (parts.size() % 2 == 1) next.push_back(std::move(parts.back()));
    parts = std::move(next);
  }
  return parts.empty() ? BMultiPolygon() : std::move(parts.front());
}

// Rings of a union: exteriors clockwise, holes counter-clockwise (boost's
// clockwise polygon type already holds them that way).
void RingsOf(const BMultiPolygon& mp, std::vector<const BRing*>& rings) {
  for (const BPolygon& p : mp) {
    rings.push_back(&p.outer());
    for (const BRing& h : p.inners()) rings.push_back(&h);
  }
}

void Dividers(const MapExpansion& map, const Pose2& ego, const GtOptions& o,
              std::vector<Piece>& out) {
  const Eigen::Vector4d q = GlobalQueryBounds(ego, o);
  const BBox range = RangeBox(o, 0.0);
  for (const std::vector<int>* layer : {&map.road_dividers(), &map.lane_dividers()})
    for (int idx : *layer) {
      if (!Overlaps(map.LineBounds(idx), q)) continue;
      const MapLine& line = map.lines()[idx];
      if (line.points.size() < 2) continue;
      ClipLine(LineToEgo(ego, line.points), range, out);
    }
}

void PedCrossings(const MapExpansion& map, const Pose2& ego, const GtOptions& o,
                  std::vector<Piece>& out) {
  const BMultiPolygon u = ClippedUnion(map, {&map.ped_crossings()}, ego, o);
  std::vector<const BRing*> rings;
  RingsOf(u, rings);
  const BBox grown = RangeBox(o, 0.2);
  for (const BRing* r : rings) ClipRing(*r, grown, out);
}

void Boundaries(const MapExpansion& map, const Pose2& ego, const GtOptions& o,
                std::vector<Piece>& out) {
  const BMultiPolygon u = ClippedUnion(map, {&map.road_segments(), &map.lane_polygons()}, ego, o);
  std::vector<const BRing*> rings;
  RingsOf(u, rings);
  const BBox shrunk = RangeBox(o, -0.2);
  for (const BRing* r : rings) ClipRing(*r, shrunk, out);
}

// MapTRv2 union_centerline: a directed graph of centreline points (rounded to
// 1 mm), lanes joined through connectivity, every root-to-leaf simple path.
void Centerlines(const MapExpansion& map, const Pose2& ego, const GtOptions& o,
                 std::vector<Piece>& out) {
  const Eigen::Vector4d q = GlobalQueryBounds(ego, o);
  const BBox range = RangeBox(o, 0.0);
  struct LanePieces {
    std::vector<std::vector<Eigen::Vector2d>> parts;
  };
  std::unordered_map<int, LanePieces> in_range;  // lane index -> clipped parts
  std::vector<int> order;
  for (int li = 0; li < static_cast<int>(map.lanes().size()); ++li) {
    const MapLane& lane = map.lanes()[li];
    if (lane.polygon < 0 || lane.arcline.empty()) continue;
    if (!Overlaps(map.LaneBounds(li), q)) continue;
    BPolygon poly;
    if (!PolygonToEgo(ego, map.polygons()[lane.polygon], poly)) continue;
    if (!bg::intersects(poly, range)) continue;
    BLine line;
    for (const Pose2& p : DiscretizeLane(lane.arcline, o.centerline_resolution_m))
      line.push_back(ToEgo(ego, {p.x, p.y}));
    std::vector<Piece> parts;
    ClipLine(line, range, parts);
    if (parts.empty()) continue;
    LanePieces lp;
    for (Piece& p : parts) lp.parts.push_back(std::move(p.points));
    in_range.emplace(li, std::move(lp));
    order.push_back(li);
  }
  if (order.empty()) return;

  // Graph over rounded points.
  std::map<std::pair<int64_t, int64_t>, int> node_of;
  std::vector<Eigen::Vector2d> node_pos;
  std::vector<std::vector<int>> succ;
  std::vector<int> indeg;
  auto node = [&](const Eigen::Vector2d& p) {
    const std::pair<int64_t, int64_t> key{std::llround(p.x() * 1000.0),
                                          std::llround(p.y() * 1000.0)};
    auto it = node_of.find(key);
    if (it != node_of.end()) return it->second;
    const int id = static_cast<int>(node_pos.size());
    node_of.emplace(key, id);
    node_pos.emplace_back(key.first / 1000.0, key.second / 1000.0);
    succ.emplace_back();
    indeg.push_back(0);
    return id;
  };
  auto edge = [&](int a, int b) {
    if (a == b) return;  // self-loops never change the paths
    auto& s = succ[a];
    if (std::find(s.begin(), s.end(), b) != s.end()) return;
    s.push_back(b);
    ++indeg[b];
  };
  for (int li : order) {
    const LanePieces& lp = in_range.at(li);
    for (const auto& part : lp.parts)
      for (size_t i = 1; i < part.size(); ++i) edge(node(part[i - 1]), node(part[i]));
  }
  for (int li : order) {
    const MapLane& lane = map.lanes()[li];
    const LanePieces& lp = in_range.at(li);
    const int start = node(lp.parts.front().front());
    const int end = node(lp.parts.back().back());
    for (const std::string& t : lane.incoming) {
      const int pi = map.FindLane(t);
      auto it = in_range.find(pi);
      if (pi >= 0 && it != in_range.end()) edge(node(it->second.parts.back().back()), start);
    }
    for (const std::string& t : lane.outgoing) {
      const int si = map.FindLane(t);
      auto it = in_range.find(si);
      if (si >= 0 && it != in_range.end()) edge(end, node(it->second.parts.front().front()));
    }
  }

  // Every simple path from a root (in-degree 0) to a leaf (out-degree 0).
  int paths = 0;
  bool capped = false;
  std::vector<char> on_path(node_pos.size(), 0);
  std::vector<int> path;
  for (int root = 0; root < static_cast<int>(node_pos.size()) && !capped; ++root) {
    if (indeg[root] != 0) continue;
    // Iterative DFS: stack of (node, next successor index).
    std::vector<std::pair<int, size_t>> stack{{root, 0}};
    path.assign(1, root);
    on_path[root] = 1;
    while (!stack.empty()) {
      auto& [v, k] = stack.back();
      if (succ[v].empty()) {
        if (path.size() >= 2) {
          BLine l, simplified;
          for (int id : path) l.push_back(BPoint(node_pos[id].x(), node_pos[id].y()));
          bg::simplify(l, simplified, 0.2);
          Piece p;
          p.points = ToEigen(simplified);
          if (p.points.size() >= 2) out.push_back(std::move(p));
          if (++paths >= o.max_centerline_paths) {
            capped = true;
            break;
          }
        }
        on_path[v] = 0;
        path.pop_back();
        stack.pop_back();
        continue;
      }
      if (k >= succ[v].size()) {
        on_path[v] = 0;
        path.pop_back();
        stack.pop_back();
        continue;
      }
      const int w = succ[v][k++];
      if (on_path[w]) continue;
      on_path[w] = 1;
      path.push_back(w);
      stack.push_back({w, 0});
    }
    for (int id : path) on_path[id] = 0;
  }
  if (capped)
    LOG_WARN("gt_map", map.path() << ": more than " << o.max_centerline_paths
                                  << " centerline paths around (" << ego.x << ", " << ego.y
                                  << "); the rest are dropped");
}

void Emit(const std::vector<Piece>& pieces, MapClass cls, const GtOptions& o,
          std::vector<MapElement>& out) {
  for (const Piece& p : pieces) {
    const double len = PolylineLength(p.points, p.closed);
    if (len <= 1e-6 || (!p.closed && len < o.min_length_m)) continue;
    MapElement e;
    e.id = static_cast<uint32_t>(out.size() + 1);
    e.class_probs.fill(0.0);
    e.class_probs[static_cast<int>(cls)] = 1.0;
    e.score = 1.0;
    e.closed = p.closed;
    const std::vector<Eigen::Vector2d> pts = p.closed ? ResampleClosed(p.points, o.num_vertices)
                                                      : ResampleOpen(p.points, o.num_vertices);
    for (const auto& v : pts) e.vertices.push_back({v.x(), v.y(), 0.0, 0.0});
    out.push_back(std::move(e));
  }
}

// Point at arc length s along a polyline with cumulative lengths cum.
Eigen::Vector2d At(const std::vector<Eigen::Vector2d>& l, const std::vector<double>& cum,
                   double s) {
  if (s <= 0) return l.front();
  if (s >= cum.back()) return l.back();
  const size_t i =
      std::upper_bound(cum.begin(), cum.end(), s) - cum.begin();  // cum[i-1] <= s < cum[i]
  const double seg = cum[i] - cum[i - 1];
  const double f = seg > 0 ? (s - cum[i - 1]) / seg : 0.0;
  return l[i - 1] + f * (l[i] - l[i - 1]);
}

}  // namespace

std::vector<Eigen::Vector2d> ResampleOpen(const std::vector<Eigen::Vector2d>& line, int n) {
  std::vector<Eigen::Vector2d> out;
  if (line.empty() || n <= 0) return out;
  std::vector<double> cum(line.size(), 0.0);
  for (size_t i = 1; i < line.size(); ++i) cum[i] = cum[i - 1] + (line[i] - line[i - 1]).norm();
  const double total = cum.back();
  for (int k = 0; k < n; ++k) {
    const double s = n == 1 ? 0.0 : total * k / (n - 1);
    out.push_back(At(line, cum, s));
  }
  return out;
}

std::vector<Eigen::Vector2d> ResampleClosed(const std::vector<Eigen::Vector2d>& ring, int n) {
  if (ring.empty() || n <= 0) return {};
  std::vector<Eigen::Vector2d> closed = ring;
  closed.push_back(ring.front());
  std::vector<double> cum(closed.size(), 0.0);
  for (size_t i = 1; i < closed.size(); ++i)
    cum[i] = cum[i - 1] + (closed[i] - closed[i - 1]).norm();
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k < n; ++k) out.push_back(At(closed, cum, cum.back() * k / n));
  return out;
}

std::vector<MapElement> ExtractGroundTruth(const MapExpansion& map, const Pose2& ego,
                                           const GtOptions& o) {
  std::vector<MapElement> out;
  std::vector<Piece> pieces;
  if (o.include_divider) {
    Dividers(map, ego, o, pieces);
    Emit(pieces, MapClass::kDivider, o, out);
  }
  if (o.include_ped_crossing) {
    pieces.clear();
    PedCrossings(map, ego, o, pieces);
    Emit(pieces, MapClass::kPedCrossing, o, out);
  }
  if (o.include_boundary) {
    pieces.clear();
    Boundaries(map, ego, o, pieces);
    Emit(pieces, MapClass::kBoundary, o, out);
  }
  if (o.include_centerline) {
    pieces.clear();
    Centerlines(map, ego, o, pieces);
    Emit(pieces, MapClass::kCenterline, o, out);
  }
  return out;
}

VectorMap ExtractGroundTruthMap(const MapExpansion& map, const Pose2& ego, int64_t stamp_ns,
                                const GtOptions& o) {
  VectorMap m;
  m.stamp_ns = stamp_ns;
  m.ego_pose = ego;
  m.range_x_m = o.range_x_m;
  m.range_y_m = o.range_y_m;
  m.producer = "ground_truth";
  m.elements = ExtractGroundTruth(map, ego, o);
  return m;
}

}  // namespace mapunc::drive
