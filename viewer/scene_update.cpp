#include "viewer/scene_update.hpp"

#include <algorithm>
#include <cmath>

namespace mapunc::viewer {
namespace {

using nlohmann::json;

// Laplace scale b -> standard deviation; an ellipse stays visible however small.
constexpr double kSigmaPerB = 1.4142135623730951;
constexpr double kMinDiameterM = 0.08;
// Prediction steps between two drawn ellipses: every step would be ~4000
// ellipses per message (~800 kB of JSON at 10 Hz), more than a viewer needs.
constexpr size_t kEllipseEverySteps = 10;

json Time(int64_t ns) { return {{"sec", ns / 1'000'000'000LL}, {"nsec", ns % 1'000'000'000LL}}; }

json Vec(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }

json YawQuat(double yaw) {
  return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw / 2)}, {"w", std::cos(yaw / 2)}};
}

json Pose(double x, double y, double z, double yaw) {
  return {{"position", Vec(x, y, z)}, {"orientation", YawQuat(yaw)}};
}

json Color(double r, double g, double b, double a) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}

json ClassColor(MapClass c, double a) {
  switch (c) {
    case MapClass::kDivider:
      return Color(1.0, 0.6, 0.1, a);
    case MapClass::kPedCrossing:
      return Color(0.2, 0.5, 1.0, a);
    case MapClass::kBoundary:
      return Color(0.9, 0.15, 0.15, a);
    case MapClass::kCenterline:
      return Color(0.3, 0.8, 0.3, a);
  }
  return Color(1, 1, 1, a);
}

json Entity(const std::string& id, int64_t stamp_ns) {
  json e = {{"timestamp", Time(stamp_ns)}, {"frame_id", kSceneFrame}, {"id", id},
            {"lifetime", Time(0)},         {"frame_locked", false},   {"metadata", json::array()}};
  for (const char* k :
       {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"})
    e[k] = json::array();
  return e;
}

json Ellipse(double x, double y, double b_x, double b_y, double yaw, const json& color) {
  const double dx = std::max(2 * kSigmaPerB * b_x, kMinDiameterM);
  const double dy = std::max(2 * kSigmaPerB * b_y, kMinDiameterM);
  return {{"pose", Pose(x, y, 0.0, yaw)}, {"size", Vec(dx, dy, 0.02)}, {"color", color}};
}

json Line(int type, double thickness, json points, const json& color) {
  return {{"type", type},  // 0 LINE_STRIP, 1 LINE_LOOP
          {"pose", Pose(0, 0, 0, 0)},
          {"thickness", thickness},
          {"scale_invariant", false},
          {"points", std::move(points)},
          {"color", color},
          {"colors", json::array()},
          {"indices", json::array()}};
}

json Update(json entity) {
  return {{"deletions", json::array()}, {"entities", {std::move(entity)}}};
}

}  // namespace

json MapSceneUpdate(const VectorMap& map) {
  json e = Entity("map", map.stamp_ns);
  const Pose2& ego = map.ego_pose;
  for (const MapElement& el : map.elements) {
    json points = json::array();
    for (const MapVertex& v : el.vertices) {
      const Eigen::Vector2d g = ego.ToParent({v.x, v.y});
      points.push_back(Vec(g.x(), g.y(), 0.05));
      e["spheres"].push_back(
          Ellipse(g.x(), g.y(), v.b_x, v.b_y, ego.yaw, ClassColor(el.Label(), 0.35)));
    }
    e["lines"].push_back(
        Line(el.closed ? 1 : 0, 0.15, std::move(points), ClassColor(el.Label(), 1.0)));
  }
  e["cubes"].push_back({{"pose", Pose(ego.x, ego.y, 0.8, ego.yaw)},
                        {"size", Vec(4.6, 1.9, 1.6)},
                        {"color", Color(0.9, 0.9, 0.9, 0.8)}});
  return Update(std::move(e));
}

json PredictionsSceneUpdate(const PredictionSet& predictions) {
  json e = Entity("predictions", predictions.stamp_ns);
  for (const AgentPrediction& a : predictions.agents) {
    for (size_t m = 0; m < a.modes.size(); ++m) {
      const TrajectoryMode& mode = a.modes[m];
      const double p = std::clamp(mode.probability, 0.0, 1.0);
      // Hue by mode rank, opacity and width by probability.
      const double hue = static_cast<double>(m) / std::max<size_t>(1, a.modes.size());
      const json color =
          Color(0.4 + 0.6 * hue, 0.2 + 0.6 * (1 - hue), 1.0 - 0.5 * hue, 0.3 + 0.7 * p);
      json points = json::array();
      for (size_t k = 0; k < mode.steps.size(); ++k) {
        const TrajectoryStep& s = mode.steps[k];
        points.push_back(Vec(s.x, s.y, 0.1));
        // The uncertainty every kEllipseEverySteps steps (1 s at 10 Hz) and at the end.
        if ((k + 1) % kEllipseEverySteps == 0 || k + 1 == mode.steps.size())
          e["spheres"].push_back(
              Ellipse(s.x, s.y, s.b_x, s.b_y, 0.0, Color(0.6, 0.3, 0.9, 0.1 + 0.3 * p)));
      }
      e["lines"].push_back(Line(0, 0.05 + 0.3 * p, std::move(points), color));
    }
  }
  return Update(std::move(e));
}

const char* SceneUpdateJsonSchema() {
  return R"json({
  "title": "foxglove.SceneUpdate",
  "type": "object",
  "properties": {
    "deletions": {"type": "array", "items": {"type": "object", "properties": {
      "timestamp": {"$ref": "#/$defs/time"}, "type": {"type": "integer"}, "id": {"type": "string"}}}},
    "entities": {"type": "array", "items": {"type": "object", "properties": {
      "timestamp": {"$ref": "#/$defs/time"},
      "frame_id": {"type": "string"},
      "id": {"type": "string"},
      "lifetime": {"$ref": "#/$defs/time"},
      "frame_locked": {"type": "boolean"},
      "metadata": {"type": "array", "items": {"type": "object", "properties": {
        "key": {"type": "string"}, "value": {"type": "string"}}}},
      "arrows": {"type": "array", "items": {"type": "object"}},
      "cubes": {"type": "array", "items": {"type": "object", "properties": {
        "pose": {"$ref": "#/$defs/pose"}, "size": {"$ref": "#/$defs/vector3"},
        "color": {"$ref": "#/$defs/color"}}}},
      "spheres": {"type": "array", "items": {"type": "object", "properties": {
        "pose": {"$ref": "#/$defs/pose"}, "size": {"$ref": "#/$defs/vector3"},
        "color": {"$ref": "#/$defs/color"}}}},
      "cylinders": {"type": "array", "items": {"type": "object"}},
      "lines": {"type": "array", "items": {"type": "object", "properties": {
        "type": {"type": "integer"}, "pose": {"$ref": "#/$defs/pose"},
        "thickness": {"type": "number"}, "scale_invariant": {"type": "boolean"},
        "points": {"type": "array", "items": {"$ref": "#/$defs/vector3"}},
        "color": {"$ref": "#/$defs/color"},
        "colors": {"type": "array", "items": {"$ref": "#/$defs/color"}},
        "indices": {"type": "array", "items": {"type": "integer"}}}}},
      "triangles": {"type": "array", "items": {"type": "object"}},
      "texts": {"type": "array", "items": {"type": "object"}},
      "models": {"type": "array", "items": {"type": "object"}}}}}
  },
  "$defs": {
    "time": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
    "vector3": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}},
    "quaternion": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}},
    "pose": {"type": "object", "properties": {"position": {"$ref": "#/$defs/vector3"}, "orientation": {"$ref": "#/$defs/quaternion"}}},
    "color": {"type": "object", "properties": {"r": {"type": "number"}, "g": {"type": "number"}, "b": {"type": "number"}, "a": {"type": "number"}}}
  }
})json";
}

}  // namespace mapunc::viewer
