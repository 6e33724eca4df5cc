#include "drive/nuscenes_tables.hpp"

namespace mapunc::drive {

namespace fs = std::filesystem;
using namespace json_fields;

const Json& Table::Get(const Where& from, const std::string& field,
                       const std::string& token) const {
  auto it = index.find(token);
  if (it == index.end())
    Fail(from, field,
         "refers to token '" + token + "' which is not in " + file + " (dangling token)");
  return rows[it->second];
}

Table LoadTable(const fs::path& dir, const std::string& name) {
  Table t;
  const fs::path p = dir / (name + ".json");
  t.file = p.string();
  if (!fs::exists(p)) throw DriveError(t.file + ": missing table " + name + ".json");
  t.rows = ReadJsonFile(t.file);
  if (!t.rows.is_array()) throw DriveError(t.file + ": malformed table: top level is not a list");
  t.index.reserve(t.rows.size());
  for (size_t i = 0; i < t.rows.size(); ++i) {
    const Where w{t.file, t.rows[i]};
    const std::string tok = String(w, "token");
    if (!t.index.emplace(tok, i).second) throw DriveError(t.file + ": duplicate token " + tok);
  }
  return t;
}

NuScenesTables LoadNuScenesTables(const fs::path& dir) {
  NuScenesTables t;
  t.attribute = LoadTable(dir, "attribute");
  t.calibrated_sensor = LoadTable(dir, "calibrated_sensor");
  t.category = LoadTable(dir, "category");
  t.ego_pose = LoadTable(dir, "ego_pose");
  t.instance = LoadTable(dir, "instance");
  t.log = LoadTable(dir, "log");
  t.map = LoadTable(dir, "map");
  t.sample = LoadTable(dir, "sample");
  t.sample_annotation = LoadTable(dir, "sample_annotation");
  t.sample_data = LoadTable(dir, "sample_data");
  t.scene = LoadTable(dir, "scene");
  t.sensor = LoadTable(dir, "sensor");
  t.visibility = LoadTable(dir, "visibility");
  return t;
}

}  // namespace mapunc::drive
