// Inputs shared by `mapunc eval` and `mapunc viz`: the recording file, the drive's version,
// decoding recorded maps and predictions into core types, and the scene a stamp belongs to.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/agent_types.hpp"
#include "common/map_types.hpp"
#include "dds/bag_io.hpp"
#include "drive/map_expansion.hpp"
#include "drive/nuscenes_drive.hpp"
#include "recording/bag.hpp"

namespace mapunc::tools::eval_inputs {

/// A recording is a bag file, or a directory holding one (*.db3 first, else its only file).
/// Throws std::runtime_error naming the path when there is none or several.
std::string ResolveBagPath(const std::string& path);

/// --version, or the only table directory of the dataroot.
std::string ResolveVersion(const std::string& dataroot, const std::string& version);

/// Every map of the recording that decodes and passes the adapter's checks, with its validity
/// flag; undecodable and rejected messages are counted in *counts.
struct RecordedMap {
  VectorMap map;
  bool valid = true;
};
std::vector<RecordedMap> ReadRecordedMaps(const BagReader& bag, dds::ReadCounts* counts);

/// The scene whose time span holds `stamp_ns`, or nullptr.
const drive::SceneInfo* SceneAt(const drive::NuScenesDrive& drive, int64_t stamp_ns);

/// Map expansions by location, loaded once each.
class ExpansionCache {
 public:
  explicit ExpansionCache(const drive::NuScenesDrive& drive) : drive_(drive) {}
  /// Whether the drive holds a map expansion for `location` (real drives may hold none).
  bool Has(const std::string& location) const;
  const drive::MapExpansion& Get(const std::string& location);

 private:
  const drive::NuScenesDrive& drive_;
  std::map<std::string, std::unique_ptr<drive::MapExpansion>> cache_;
};

}  // namespace mapunc::tools::eval_inputs
