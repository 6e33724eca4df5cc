// The nuScenes tables of one version directory (<dataroot>/<version>/*.json),
// read and indexed by token, before anything is joined: a missing table, a
// row without a token or a duplicate token throws DriveError naming the file.
// Internal to mapunc_drive (nuscenes_join.hpp joins them into scenes).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <unordered_map>

#include "drive/json_fields.hpp"

namespace mapunc::drive {

/// One table's rows keyed by token, with the file name kept for messages.
struct Table {
  std::string file;
  json_fields::Json rows;
  std::unordered_map<std::string, size_t> index;

  /// The row of `token`; a dangling token fails naming `from` and `field`.
  const json_fields::Json& Get(const json_fields::Where& from, const std::string& field,
                               const std::string& token) const;
  bool Has(const std::string& token) const { return index.count(token) > 0; }
};

/// Every table the drive reader needs (map.json is read for its checks only).
struct NuScenesTables {
  Table attribute, calibrated_sensor, category, ego_pose, instance, log, map, sample,
      sample_annotation, sample_data, scene, sensor, visibility;
};

/// Reads <dir>/<name>.json: a list of rows with unique tokens.
Table LoadTable(const std::filesystem::path& dir, const std::string& name);

/// Reads every table of `dir`, in file-name order (the first missing one is reported).
NuScenesTables LoadNuScenesTables(const std::filesystem::path& dir);

}  // namespace mapunc::drive
