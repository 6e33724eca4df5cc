// Map expansion writer (see map_expansion_writer.hpp). Field names and
// layer structure follow the devkit's map expansion v1.3 files.
#include "synth/map_expansion_writer.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "synth/rng.hpp"

namespace mapunc::synth {
namespace {

using Json = nlohmann::ordered_json;

double R6(double v) { return std::round(v * 1e6) / 1e6; }

void DpRecurse(const std::vector<Vec2>& p, size_t a, size_t b, double tol,
               std::vector<bool>& keep) {
  if (b <= a + 1) return;
  const Vec2 d = p[b] - p[a];
  const double len = d.norm();
  double best = -1.0;
  size_t idx = a;
  for (size_t i = a + 1; i < b; ++i) {
    const Vec2 q = p[i] - p[a];
    const double dist = len > 1e-12 ? std::abs(d.x() * q.y() - d.y() * q.x()) / len : q.norm();
    if (dist > best) best = dist, idx = i;
  }
  if (best > tol) {
    keep[idx] = true;
    DpRecurse(p, a, idx, tol, keep);
    DpRecurse(p, idx, b, tol, keep);
  }
}

class ExpansionBuilder {
 public:
  explicit ExpansionBuilder(uint64_t seed) : seed_(seed) {
    for (const char* layer :
         {"polygon", "line", "node", "drivable_area", "road_segment", "road_block", "lane",
          "ped_crossing", "walkway", "stop_line", "carpark_area", "road_divider", "lane_divider",
          "traffic_light", "lane_connector"})
      j_[layer] = Json::array();
    j_["arcline_path_3"] = Json::object();
    j_["connectivity"] = Json::object();
  }

  std::string Token(const std::string& name) { return MakeToken(seed_, "map/" + name); }

  std::string Node(const Vec2& p) {
    const std::string t = Token("node/" + std::to_string(n_nodes_++));
    j_["node"].push_back(Json{{"token", t}, {"x", R6(p.x())}, {"y", R6(p.y())}});
    return t;
  }
  std::string Polygon(const std::vector<Vec2>& poly) {
    Json nodes = Json::array();
    std::vector<Vec2> ring = poly;
    if (ring.size() > 2 && (ring.front() - ring.back()).norm() < 1e-9) ring.pop_back();
    for (const auto& p : Simplify(ring, 0.01)) nodes.push_back(Node(p));
    const std::string t = Token("polygon/" + std::to_string(n_polys_++));
    j_["polygon"].push_back(
        Json{{"token", t}, {"exterior_node_tokens", nodes}, {"holes", Json::array()}});
    return t;
  }
  std::string Line(const std::vector<Vec2>& line) {
    Json nodes = Json::array();
    for (const auto& p : Simplify(line, 0.01)) nodes.push_back(Node(p));
    const std::string t = Token("line/" + std::to_string(n_lines_++));
    j_["line"].push_back(Json{{"token", t}, {"node_tokens", nodes}});
    return t;
  }
  Json DividerSegments(const std::vector<Vec2>& boundary, const std::string& type) {
    Json segs = Json::array();
    for (const auto& p : Simplify(boundary, 0.01))
      segs.push_back(Json{{"node_token", Node(p)}, {"segment_type", type}});
    return segs;
  }

  void AddWorld(const World& w, int scene) {
    const std::string sp = "s" + std::to_string(scene) + "/";
    // Drivable area: every road segment polygon of the scene.
    Json da_polys = Json::array();
    std::vector<std::string> seg_tokens;
    const std::string da_token = Token(sp + "drivable_area");
    for (size_t i = 0; i < w.segments.size(); ++i) {
      const std::string poly = Polygon(w.segments[i].polygon);
      da_polys.push_back(poly);
      const std::string t = Token(sp + "road_segment/" + std::to_string(i));
      seg_tokens.push_back(t);
      j_["road_segment"].push_back(Json{{"token", t},
                                        {"polygon_token", poly},
                                        {"is_intersection", w.segments[i].intersection},
                                        {"drivable_area_token", da_token}});
    }
    j_["drivable_area"].push_back(Json{{"token", da_token}, {"polygon_tokens", da_polys}});
    std::vector<std::string> lane_tokens;
    for (size_t i = 0; i < w.lanes.size(); ++i) lane_tokens.push_back(Token(sp + w.lanes[i].name));
    for (size_t i = 0; i < w.lanes.size(); ++i) {
      const Lane& l = w.lanes[i];
      std::vector<Vec2> poly = l.left;
      for (auto it = l.right.rbegin(); it != l.right.rend(); ++it) poly.push_back(*it);
      const std::string pt = Polygon(poly);
      if (l.connector) {
        j_["lane_connector"].push_back(Json{{"token", lane_tokens[i]}, {"polygon_token", pt}});
      } else {
        j_["lane"].push_back(
            Json{{"token", lane_tokens[i]},
                 {"polygon_token", pt},
                 {"lane_type", "CAR"},
                 {"from_edge_line_token", Line({l.left.front(), l.right.front()})},
                 {"to_edge_line_token", Line({l.left.back(), l.right.back()})},
                 {"left_lane_divider_segments", DividerSegments(l.left, l.left_type)},
                 {"right_lane_divider_segments", DividerSegments(l.right, l.right_type)}});
      }
      Json arcs = Json::array();
      for (const ArcPiece& a : l.arcs) {
        Json seg = Json::array({0.0, 0.0, 0.0});
        const int slot = a.kind == 'L' ? 0 : (a.kind == 'S' ? 1 : 2);
        seg[slot] = R6(a.length_m);
        arcs.push_back(Json{{"start_pose", {R6(a.start.x), R6(a.start.y), R6(a.start.yaw)}},
                            {"end_pose", {R6(a.end.x), R6(a.end.y), R6(a.end.yaw)}},
                            {"shape", "LSR"},
                            {"radius", R6(a.kind == 'S' ? 999.0 : a.radius_m)},
                            {"segment_length", seg}});
      }
      j_["arcline_path_3"][lane_tokens[i]] = arcs;
      Json in = Json::array(), out = Json::array();
      for (int k : l.incoming) in.push_back(lane_tokens[k]);
      for (int k : l.outgoing) out.push_back(lane_tokens[k]);
      j_["connectivity"][lane_tokens[i]] = Json{{"incoming", in}, {"outgoing", out}};
    }
    for (size_t i = 0; i < w.dividers.size(); ++i) {
      const Divider& d = w.dividers[i];
      const std::string t = Token(sp + "divider/" + std::to_string(i));
      const std::string lt = Line(d.line);
      if (d.road_divider) {
        j_["road_divider"].push_back(
            Json{{"token", t}, {"line_token", lt}, {"road_segment_token", seg_tokens[d.segment]}});
      } else {
        j_["lane_divider"].push_back(
            Json{{"token", t},
                 {"line_token", lt},
                 {"lane_divider_segments", DividerSegments(d.line, d.segment_type)}});
      }
    }
    std::vector<std::string> crossing_tokens;
    for (size_t i = 0; i < w.crossings.size(); ++i) {
      const Crossing& c = w.crossings[i];
      const std::string t = Token(sp + "ped_crossing/" + std::to_string(i));
      crossing_tokens.push_back(t);
      j_["ped_crossing"].push_back(
          Json{{"token", t},
               {"polygon_token", Polygon({c.corners.begin(), c.corners.end()})},
               {"road_segment_token", c.segment >= 0 ? seg_tokens[c.segment] : ""}});
    }
    for (size_t i = 0; i < w.stop_lines.size(); ++i) {
      const StopLine& s = w.stop_lines[i];
      Json crossings = Json::array();
      if (s.crossing >= 0) crossings.push_back(crossing_tokens[s.crossing]);
      j_["stop_line"].push_back(
          Json{{"token", Token(sp + "stop_line/" + std::to_string(i))},
               {"polygon_token", Polygon({s.corners.begin(), s.corners.end()})},
               {"stop_line_type", s.crossing >= 0 ? "PED_CROSSING" : "STOP_SIGN"},
               {"ped_crossing_tokens", crossings},
               {"traffic_light_tokens", Json::array()},
               {"road_block_token", ""}});
    }
    for (size_t i = 0; i < w.carpark_areas.size(); ++i)
      j_["carpark_area"].push_back(Json{{"token", Token(sp + "carpark_area/" + std::to_string(i))},
                                        {"polygon_token", Polygon(w.carpark_areas[i])}});
    for (size_t i = 0; i < w.walkways.size(); ++i)
      j_["walkway"].push_back(Json{{"token", Token(sp + "walkway/" + std::to_string(i))},
                                   {"polygon_token", Polygon(w.walkways[i])}});
  }

  Json Finish(const Vec2& canvas) {
    Json out;
    out["version"] = "1.3";
    out["canvas_edge"] = {R6(canvas.x()), R6(canvas.y())};
    for (auto it = j_.begin(); it != j_.end(); ++it) out[it.key()] = it.value();
    return out;
  }

 private:
  uint64_t seed_;
  Json j_;
  int n_nodes_ = 0, n_polys_ = 0, n_lines_ = 0;
};

}  // namespace

std::vector<Vec2> Simplify(const std::vector<Vec2>& line, double tol_m) {
  if (line.size() < 3) return line;
  std::vector<bool> keep(line.size(), false);
  keep.front() = keep.back() = true;
  DpRecurse(line, 0, line.size() - 1, tol_m, keep);
  std::vector<Vec2> out;
  for (size_t i = 0; i < line.size(); ++i)
    if (keep[i]) out.push_back(line[i]);
  return out;
}

void WriteMapExpansion(const std::vector<const World*>& worlds, uint64_t seed, const Vec2& canvas_m,
                       const std::string& path) {
  ExpansionBuilder b(seed);
  for (size_t i = 0; i < worlds.size(); ++i) b.AddWorld(*worlds[i], static_cast<int>(i));
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << b.Finish(canvas_m).dump();
  if (!f) throw std::runtime_error("write failed: " + path);
}

void WriteBasemapPng(const std::vector<const World*>& worlds, const Vec2& canvas_m, double px_per_m,
                     const std::string& path) {
  const int w = std::max(1, static_cast<int>(std::ceil(canvas_m.x() * px_per_m)));
  const int h = std::max(1, static_cast<int>(std::ceil(canvas_m.y() * px_per_m)));
  cv::Mat img(h, w, CV_8UC1, cv::Scalar(0));
  for (const World* world : worlds)
    for (const auto& s : world->segments) {
      std::vector<cv::Point> pts;
      // Image rows grow southwards: y = 0 is the canvas' north edge.
      for (const auto& p : s.polygon)
        pts.emplace_back(static_cast<int>(std::lround(p.x() * px_per_m * 8)),
                         static_cast<int>(std::lround((canvas_m.y() - p.y()) * px_per_m * 8)));
      const cv::Point* d = pts.data();
      const int n = static_cast<int>(pts.size());
      cv::fillPoly(img, &d, &n, 1, cv::Scalar(255), cv::LINE_8, 3);
    }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write " + path);
}

}  // namespace mapunc::synth
