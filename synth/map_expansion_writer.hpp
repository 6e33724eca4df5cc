// Writes the vector map of generated scenes in the nuScenes map-expansion
// schema (maps/expansion/<location>.json, as the devkit's NuScenesMap reads
// it) and the map table's basemap PNG.
#pragma once

#include <string>
#include <vector>

#include "synth/road_world.hpp"

namespace mapunc::synth {

/// Writes `path` (the expansion JSON) for all worlds of one location.
/// Throws std::runtime_error when the file cannot be written.
void WriteMapExpansion(const std::vector<const World*>& worlds, uint64_t seed, const Vec2& canvas_m,
                       const std::string& path);

/// A grey-scale drivable-area mask of the canvas (`px_per_m` pixels per metre), as PNG.
void WriteBasemapPng(const std::vector<const World*>& worlds, const Vec2& canvas_m, double px_per_m,
                     const std::string& path);

/// Douglas-Peucker simplification (keeps the end points).
std::vector<Vec2> Simplify(const std::vector<Vec2>& line, double tol_m);

}  // namespace mapunc::synth
