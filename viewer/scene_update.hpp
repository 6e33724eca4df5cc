// foxglove.SceneUpdate messages (JSON,
// https://docs.foxglove.dev/docs/visualization/message-schemas/scene-update) drawing what mapunc
// publishes in Foxglove's 3D panel without a custom panel, everything in the drive's "global"
// frame:
//   entity "map":         each element as a line (colour by most probable
//                         class), a flat ellipse of 1 sigma (sqrt(2) b per
//                         axis, rotated with the ego) at every vertex, the ego
//                         as a box;
//   entity "predictions": each agent's modes as lines (width and opacity by
//                         probability), the 1-sigma ellipse every second
//                         (10 steps) and at the horizon.
// An entity replaces the previous one of the same id, so the scene always
// shows the latest map and the latest predictions.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "common/agent_types.hpp"
#include "common/map_types.hpp"

namespace mapunc::viewer {

inline constexpr const char* kSceneTopic = "mapunc/scene";
inline constexpr const char* kSceneSchemaName = "foxglove.SceneUpdate";
inline constexpr const char* kSceneFrame = "global";

/// The JSON Schema of foxglove.SceneUpdate as far as these messages use it.
const char* SceneUpdateJsonSchema();

/// The map entity (the map's ego_pose places it in the global frame).
nlohmann::json MapSceneUpdate(const VectorMap& map);
/// The predictions entity.
nlohmann::json PredictionsSceneUpdate(const PredictionSet& predictions);

}  // namespace mapunc::viewer
