// Inputs shared by `mapunc eval` and `mapunc viz`: the recording file, the drive's version,
// decoding recorded maps and predictions into core types, and the scene a stamp belongs to.
// Header-only so each command stays one file (tools/CMakeLists.txt globs cmd_*.cpp).
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/agent_types.hpp"
#include "common/map_types.hpp"
#include "dds/bag_io.hpp"
#include "dds/topic_registry.hpp"
#include "drive/map_expansion.hpp"
#include "drive/nuscenes_drive.hpp"
#include "recording/bag.hpp"

namespace mapunc::tools::eval_inputs {

/// A recording is a bag file, or a directory holding one (*.db3 first, else its only file).
inline std::string ResolveBagPath(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw std::runtime_error("recording '" + path + "' does not exist");
  if (!fs::is_directory(path)) return path;
  std::vector<fs::path> db3, files;
  for (const auto& entry : fs::directory_iterator(path)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".db3") == 0)
      db3.push_back(entry.path());
    else if (name != "metadata.yaml" && name.find("-wal") == std::string::npos &&
             name.find("-shm") == std::string::npos)
      files.push_back(entry.path());
  }
  if (db3.size() == 1) return db3[0].string();
  if (db3.empty() && files.size() == 1) return files[0].string();
  throw std::runtime_error("recording directory '" + path +
                           "' must hold exactly one .db3 file (or one file)");
}

/// --version, or the only directory under the dataroot that holds scene.json.
inline std::string ResolveVersion(const std::string& dataroot, const std::string& version) {
  if (!version.empty()) return version;
  namespace fs = std::filesystem;
  std::vector<std::string> found;
  if (fs::is_directory(dataroot))
    for (const auto& entry : fs::directory_iterator(dataroot))
      if (entry.is_directory() && fs::exists(entry.path() / "scene.json"))
        found.push_back(entry.path().filename().string());
  if (found.size() != 1)
    throw std::runtime_error("cannot tell the version of drive '" + dataroot + "' (" +
                             std::to_string(found.size()) +
                             " directories with scene.json): pass --version");
  return found[0];
}

inline Pose3 ToPose3(const msg::Pose& p) {
  Pose3 out;
  out.translation = {p.position_m().x(), p.position_m().y(), p.position_m().z()};
  out.rotation = Eigen::Quaterniond(p.orientation().w(), p.orientation().x(), p.orientation().y(),
                                    p.orientation().z())
                     .normalized();
  return out;
}

/// A recorded map in core form. Class probabilities are placed by class name, so a producer
/// listing its classes in another order is still read right; unknown names are dropped.
inline VectorMap ToVectorMap(const msg::ProbVectorMap& m) {
  VectorMap out;
  out.stamp_ns = m.header().stamp_ns();
  out.input_stamps_ns = m.header().input_stamps_ns();
  out.ego_pose = ToPose3(m.ego_pose()).Planar();
  out.range_x_m = m.range_x_m();
  out.range_y_m = m.range_y_m();
  out.producer = m.header().producer().to_string();
  std::vector<int> slot;
  for (size_t i = 0; i < m.class_names().size(); ++i) {
    int s = i < kNumMapClasses ? static_cast<int>(i) : -1;  // no names: contract order
    for (int c = 0; c < kNumMapClasses; ++c)
      if (m.class_names()[i].to_string() == kMapClassNames[c]) s = c;
    slot.push_back(s);
  }
  for (const auto& e : m.elements()) {
    MapElement el;
    el.id = e.element_id();
    for (size_t i = 0; i < e.class_probabilities().size(); ++i) {
      const int s = i < slot.size() ? slot[i] : (i < kNumMapClasses ? static_cast<int>(i) : -1);
      if (s >= 0) el.class_probs[s] = e.class_probabilities()[i];
    }
    el.score = e.score();
    el.closed = e.closed();
    for (const auto& v : e.vertices())
      el.vertices.push_back({v.x_m(), v.y_m(), v.b_x_m(), v.b_y_m()});
    out.elements.push_back(std::move(el));
  }
  return out;
}

inline PredictionSet ToPredictionSet(const msg::PredictedTrajectories& p) {
  PredictionSet out;
  out.stamp_ns = p.header().stamp_ns();
  const auto& inputs = p.header().input_stamps_ns();
  if (inputs.size() >= 2) out.map_stamp_ns = inputs[0], out.tracks_stamp_ns = inputs[1];
  out.step_s = 1e-9 * static_cast<double>(p.step_ns());
  for (const auto& a : p.agents()) {
    AgentPrediction ap;
    ap.agent_id = a.track_id();
    ap.cls = static_cast<AgentClass>(static_cast<int>(a.object_class()));
    for (const auto& m : a.modes()) {
      TrajectoryMode mode;
      mode.probability = m.probability();
      for (const auto& s : m.points())
        mode.steps.push_back({s.x_m(), s.y_m(), s.b_x_m(), s.b_y_m()});
      ap.modes.push_back(std::move(mode));
    }
    out.agents.push_back(std::move(ap));
  }
  return out;
}

/// The scene whose time span holds `stamp_ns`, or nullptr.
inline const drive::SceneInfo* SceneAt(const drive::NuScenesDrive& drive, int64_t stamp_ns) {
  for (const auto& s : drive.scenes())
    if (stamp_ns >= s.start_ns() && stamp_ns <= s.end_ns()) return &s;
  return nullptr;
}

/// Map expansions by location, loaded once each.
class ExpansionCache {
 public:
  explicit ExpansionCache(const drive::NuScenesDrive& drive) : drive_(drive) {}
  const drive::MapExpansion& Get(const std::string& location) {
    auto it = cache_.find(location);
    if (it == cache_.end())
      it = cache_
               .emplace(location, std::make_unique<drive::MapExpansion>(
                                      drive::MapExpansion::Load(drive_.MapExpansionPath(location))))
               .first;
    return *it->second;
  }

 private:
  const drive::NuScenesDrive& drive_;
  std::map<std::string, std::unique_ptr<drive::MapExpansion>> cache_;
};

}  // namespace mapunc::tools::eval_inputs
