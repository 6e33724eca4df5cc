// Strict field access for the nuScenes JSON tables: every failure names the
// file, the record and the field (DriveError). Internal to mapunc_drive.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "drive/nuscenes_drive.hpp"

namespace mapunc::drive::json_fields {

using Json = nlohmann::json;

/// Reads a whole JSON file; throws DriveError "<path>: cannot open" / "malformed JSON: ...".
Json ReadJsonFile(const std::string& path);

/// Context of a record for messages: "<file>: record <token>".
struct Where {
  const std::string& file;
  const Json& record;
  std::string Describe() const;
};

[[noreturn]] void Fail(const Where& w, const std::string& field, const std::string& what);

const Json& Field(const Where& w, const std::string& field);
std::string String(const Where& w, const std::string& field);
/// A string field that may be "" or null (returns "").
std::string OptionalString(const Where& w, const std::string& field);
int64_t Int(const Where& w, const std::string& field);
double Number(const Where& w, const std::string& field);
bool Bool(const Where& w, const std::string& field);
Eigen::Vector3d Vec3(const Where& w, const std::string& field);
/// nuScenes quaternion [w, x, y, z], normalised; rejects a zero quaternion.
Eigen::Quaterniond Quat(const Where& w, const std::string& field);
std::vector<std::string> StringList(const Where& w, const std::string& field);
std::vector<double> NumberList(const Where& w, const std::string& field);

}  // namespace mapunc::drive::json_fields
