#include "drive/map_expansion.hpp"

#include <cmath>
#include <limits>

#include "common/log.hpp"
#include "drive/json_fields.hpp"

namespace mapunc::drive {

using namespace json_fields;

// ---- arcline paths, following nuscenes-devkit map_expansion/arcline_path_utils.py

namespace {

// Angle in [-pi, pi) (Python's modulo keeps the sign of the divisor).
double PrincipalValue(double a) {
  const double two_pi = 2.0 * kPi;
  double m = std::fmod(a + kPi, two_pi);
  if (m < 0) m += two_pi;
  return m - kPi;
}

// 0 straight, -1 right, +1 left for each of the three segments.
void SegmentSign(const std::string& shape, int sign[3]) {
  sign[0] = (shape == "LRL" || shape == "LSL" || shape == "LSR") ? 1 : -1;
  sign[1] = shape == "RLR" ? 1 : (shape == "LRL" ? -1 : 0);
  sign[2] = (shape == "LRL" || shape == "LSL" || shape == "RSL") ? 1 : -1;
}

// Tangent-space element of each segment: unit forward speed, curvature sign / radius.
void LieAlgebra(const ArclinePath& path, Pose2 out[3]) {
  int sign[3];
  SegmentSign(path.shape, sign);
  for (int i = 0; i < 3; ++i) out[i] = {1.0, 0.0, path.radius > 0 ? sign[i] / path.radius : 0.0};
}

// Group exponential of a tangent element over `step` metres.
Pose2 TransformationAtStep(const Pose2& p, double step) {
  const double theta = p.yaw * step;
  const double c = std::cos(theta), s = std::sin(theta);
  if (std::abs(p.yaw) < 1e-6) return {p.x * step, p.y * step, theta};
  return {(p.y * (c - 1.0) + p.x * s) / p.yaw, (p.x * (1.0 - c) + p.y * s) / p.yaw, theta};
}

Pose2 ApplyAffine(const Pose2& pose, const Pose2& t) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {c * t.x - s * t.y + pose.x, s * t.x + c * t.y + pose.y, PrincipalValue(pose.yaw + t.yaw)};
}

}  // namespace

Pose2 ArclinePoseAtLength(const ArclinePath& path, double pos) {
  pos = std::max(0.0, std::min(pos, path.Length()));
  Pose2 result = path.start_pose;
  Pose2 bp[3];
  LieAlgebra(path, bp);
  for (int i = 0; i < 3; ++i) {
    const double length = path.segment_length[i];
    if (pos <= length) {
      result = ApplyAffine(result, TransformationAtStep(bp[i], pos));
      break;
    }
    result = ApplyAffine(result, TransformationAtStep(bp[i], length));
    pos -= length;
  }
  return result;
}

std::vector<Pose2> DiscretizeArclinePath(const ArclinePath& path, double resolution_m) {
  const double length = path.Length();
  if (!(resolution_m > 0) || !std::isfinite(length) || length / resolution_m > 1e7) return {};
  const int n = static_cast<int>(std::max(std::ceil(length / resolution_m) + 1.5, 2.0));
  const double res = length / (n - 1);
  const double cumulative[3] = {path.segment_length[0],
                                path.segment_length[0] + path.segment_length[1], length + res};
  Pose2 algebra[3];
  LieAlgebra(path, algebra);
  Pose2 temp = path.start_pose;
  int g_i = 0;
  double g_s = 0.0;
  std::vector<Pose2> out;
  out.reserve(n);
  for (int step = 0; step < n; ++step) {
    const double s = step * res;
    // As the devkit: one segment switch per step at most.
    if (s > cumulative[g_i] && g_i < 2) {
      temp = ArclinePoseAtLength(path, s);
      g_s = s;
      ++g_i;
    }
    out.push_back(ApplyAffine(temp, TransformationAtStep(algebra[g_i], s - g_s)));
  }
  return out;
}

std::vector<Pose2> DiscretizeLane(const std::vector<ArclinePath>& paths, double resolution_m) {
  std::vector<Pose2> out;
  for (const ArclinePath& p : paths) {
    std::vector<Pose2> d = DiscretizeArclinePath(p, resolution_m);
    out.insert(out.end(), d.begin(), d.end());
  }
  return out;
}

// ---- loading

namespace {

Eigen::Vector4d EmptyBounds() {
  const double inf = std::numeric_limits<double>::infinity();
  return {inf, inf, -inf, -inf};
}
void Grow(Eigen::Vector4d& b, const Eigen::Vector2d& p) {
  b[0] = std::min(b[0], p.x());
  b[1] = std::min(b[1], p.y());
  b[2] = std::max(b[2], p.x());
  b[3] = std::max(b[3], p.y());
}

const Json& Layer(const Json& root, const std::string& file, const std::string& name,
                  bool required) {
  static const Json kEmpty = Json::array();
  auto it = root.find(name);
  if (it == root.end()) {
    if (required) throw DriveError(file + ": layer '" + name + "' is missing");
    return kEmpty;
  }
  if (!it->is_array()) throw DriveError(file + ": layer '" + name + "' is not a list");
  return *it;
}

constexpr double kMaxArclineLength_m = 1e5;
constexpr double kMaxCoordinate_m = 1e7;

Pose2 PoseOf(const Where& w, const std::string& field) {
  const std::vector<double> v = NumberList(w, field);
  if (v.size() < 3) Fail(w, field, "must be [x, y, yaw]");
  return {v[0], v[1], v[2]};
}

}  // namespace

MapExpansion MapExpansion::Load(const std::string& path) {
  MapExpansion m;
  m.path_ = path;
  const Json root = ReadJsonFile(path);
  if (!root.is_object()) throw DriveError(path + ": malformed map expansion: not a JSON object");
  if (root.contains("version") && root["version"].is_string())
    m.version_ = root["version"].get<std::string>();
  if (root.contains("canvas_edge") && root["canvas_edge"].is_array() &&
      root["canvas_edge"].size() == 2 && root["canvas_edge"][0].is_number() &&
      root["canvas_edge"][1].is_number())
    m.canvas_edge_ = {root["canvas_edge"][0].get<double>(), root["canvas_edge"][1].get<double>()};

  // Nodes.
  std::unordered_map<std::string, Eigen::Vector2d> nodes;
  for (const Json& r : Layer(root, path, "node", true)) {
    const Where w{path, r};
    nodes[String(w, "token")] = {Number(w, "x"), Number(w, "y")};
  }
  auto resolve = [&](const Where& w, const std::string& field,
                     const std::vector<std::string>& toks) {
    Polyline2 pts;
    pts.reserve(toks.size());
    for (const std::string& t : toks) {
      auto it = nodes.find(t);
      if (it == nodes.end())
        Fail(w, field,
             "refers to node '" + t + "' which is not in the node layer (dangling token)");
      pts.push_back(it->second);
    }
    return pts;
  };
  auto open_ring = [](Polyline2& ring) {
    if (ring.size() > 1 && (ring.front() - ring.back()).norm() < 1e-9) ring.pop_back();
  };

  // Lines and polygons.
  std::unordered_map<std::string, int> line_index, polygon_index;
  for (const Json& r : Layer(root, path, "line", true)) {
    const Where w{path, r};
    MapLine l;
    l.token = String(w, "token");
    l.points = resolve(w, "node_tokens", StringList(w, "node_tokens"));
    line_index[l.token] = static_cast<int>(m.lines_.size());
    Eigen::Vector4d b = EmptyBounds();
    for (const auto& p : l.points) Grow(b, p);
    m.line_bounds_.push_back(b);
    m.lines_.push_back(std::move(l));
  }
  for (const Json& r : Layer(root, path, "polygon", true)) {
    const Where w{path, r};
    MapPolygon p;
    p.token = String(w, "token");
    p.exterior = resolve(w, "exterior_node_tokens", StringList(w, "exterior_node_tokens"));
    open_ring(p.exterior);
    if (r.contains("holes")) {
      if (!r["holes"].is_array()) Fail(w, "holes", "is not a list");
      for (const Json& h : r["holes"]) {
        const Where wh{path, h};
        Polyline2 ring = resolve(w, "holes.node_tokens", StringList(wh, "node_tokens"));
        open_ring(ring);
        if (ring.size() >= 3) p.holes.push_back(std::move(ring));
      }
    }
    polygon_index[p.token] = static_cast<int>(m.polygons_.size());
    Eigen::Vector4d b = EmptyBounds();
    for (const auto& q : p.exterior) Grow(b, q);
    m.polygon_bounds_.push_back(b);
    m.polygons_.push_back(std::move(p));
  }
  auto polygon_of = [&](const Where& w, const std::string& field, const std::string& tok) {
    auto it = polygon_index.find(tok);
    if (it == polygon_index.end())
      Fail(w, field,
           "refers to polygon '" + tok + "' which is not in the polygon layer (dangling token)");
    return it->second;
  };
  auto line_of = [&](const Where& w, const std::string& field, const std::string& tok) {
    auto it = line_index.find(tok);
    if (it == line_index.end())
      Fail(w, field,
           "refers to line '" + tok + "' which is not in the line layer (dangling token)");
    return it->second;
  };

  // Semantic layers.
  for (const char* layer : {"road_segment", "lane", "ped_crossing"}) {
    std::vector<int>& dst = std::string(layer) == "road_segment" ? m.road_segments_
                            : std::string(layer) == "lane"       ? m.lane_polygons_
                                                                 : m.ped_crossings_;
    for (const Json& r : Layer(root, path, layer, true)) {
      const Where w{path + ": " + layer, r};
      dst.push_back(polygon_of(w, "polygon_token", String(w, "polygon_token")));
    }
  }
  for (const Json& r : Layer(root, path, "drivable_area", false)) {
    const Where w{path + ": drivable_area", r};
    for (const std::string& tok : StringList(w, "polygon_tokens"))
      m.drivable_areas_.push_back(polygon_of(w, "polygon_tokens", tok));
  }
  for (const char* layer : {"road_divider", "lane_divider"}) {
    std::vector<int>& dst =
        std::string(layer) == "road_divider" ? m.road_dividers_ : m.lane_dividers_;
    for (const Json& r : Layer(root, path, layer, true)) {
      const Where w{path + ": " + layer, r};
      dst.push_back(line_of(w, "line_token", String(w, "line_token")));
    }
  }

  // Lanes and connectors with their centrelines and connectivity.
  const Json* arclines = nullptr;
  if (root.contains("arcline_path_3")) {
    if (!root["arcline_path_3"].is_object())
      throw DriveError(path + ": arcline_path_3 is not an object");
    arclines = &root["arcline_path_3"];
  }
  const Json* connectivity = nullptr;
  if (root.contains("connectivity")) {
    if (!root["connectivity"].is_object())
      throw DriveError(path + ": connectivity is not an object");
    connectivity = &root["connectivity"];
  }
  int bad_paths = 0;
  for (const char* layer : {"lane", "lane_connector"}) {
    const bool connector = std::string(layer) == "lane_connector";
    for (const Json& r : Layer(root, path, layer, !connector)) {
      const Where w{path + ": " + layer, r};
      MapLane lane;
      lane.token = String(w, "token");
      lane.is_connector = connector;
      const std::string ptok = OptionalString(w, "polygon_token");
      if (!ptok.empty()) {
        auto it = polygon_index.find(ptok);
        if (it != polygon_index.end())
          lane.polygon = it->second;
        else if (!connector)
          polygon_of(w, "polygon_token", ptok);  // throws: a lane needs its polygon
      }
      if (arclines && arclines->contains(lane.token)) {
        const Json& paths = (*arclines)[lane.token];
        if (!paths.is_array())
          throw DriveError(path + ": arcline_path_3." + lane.token + " is not a list");
        for (const Json& pr : paths) {
          const Where wp{path + ": arcline_path_3." + lane.token, pr};
          ArclinePath a;
          a.start_pose = PoseOf(wp, "start_pose");
          a.end_pose = PoseOf(wp, "end_pose");
          a.shape = String(wp, "shape");
          a.radius = Number(wp, "radius");
          const std::vector<double> seg = NumberList(wp, "segment_length");
          if (seg.size() != 3) Fail(wp, "segment_length", "must have 3 lengths");
          for (int i = 0; i < 3; ++i) {
            if (seg[i] < 0) Fail(wp, "segment_length", "has a negative length");
            a.segment_length[i] = seg[i];
          }
          // Real maps have lanes of metres to a few hundred metres; a path longer
          // than the largest map is corrupt and would discretise into billions of poses.
          if (a.Length() > kMaxArclineLength_m || std::abs(a.start_pose.x) > kMaxCoordinate_m ||
              std::abs(a.start_pose.y) > kMaxCoordinate_m) {
            if (++bad_paths <= 3)
              LOG_WARN("drive", path << ": arcline_path_3." << lane.token
                                     << " has an implausible path (length " << a.Length()
                                     << " m, radius " << a.radius << "); skipped");
            continue;
          }
          lane.arcline.push_back(std::move(a));
        }
      }
      if (connectivity && connectivity->contains(lane.token)) {
        const Json& c = (*connectivity)[lane.token];
        const Where wc{path + ": connectivity." + lane.token, c};
        if (c.contains("incoming")) lane.incoming = StringList(wc, "incoming");
        if (c.contains("outgoing")) lane.outgoing = StringList(wc, "outgoing");
      }
      Eigen::Vector4d b = EmptyBounds();
      for (const Pose2& p : DiscretizeLane(lane.arcline, 1.0)) Grow(b, {p.x, p.y});
      if (lane.polygon >= 0) {
        const Eigen::Vector4d& pb = m.polygon_bounds_[lane.polygon];
        Grow(b, pb.head<2>());
        Grow(b, pb.tail<2>());
      }
      b += Eigen::Vector4d(-1, -1, 1, 1);
      m.lane_index_[lane.token] = static_cast<int>(m.lanes_.size());
      m.lane_bounds_.push_back(b);
      m.lanes_.push_back(std::move(lane));
    }
  }
  if (bad_paths > 3)
    LOG_WARN("drive", path << ": " << bad_paths << " implausible arcline paths skipped in all");
  return m;
}

int MapExpansion::FindLane(const std::string& token) const {
  auto it = lane_index_.find(token);
  return it == lane_index_.end() ? -1 : it->second;
}

}  // namespace mapunc::drive
