#include "drive/json_fields.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace mapunc::drive::json_fields {

Json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DriveError(path + ": cannot open (missing file?)");
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return Json::parse(ss.str());
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number overflow
    throw DriveError(path + ": malformed JSON: " + e.what());
  }
}

std::string Where::Describe() const {
  std::string s = file;
  if (record.is_object() && record.contains("token") && record["token"].is_string())
    s += ": record " + record["token"].get<std::string>();
  return s;
}

void Fail(const Where& w, const std::string& field, const std::string& what) {
  throw DriveError(w.Describe() + ": field '" + field + "' " + what);
}

const Json& Field(const Where& w, const std::string& field) {
  if (!w.record.is_object()) throw DriveError(w.file + ": a record is not a JSON object");
  auto it = w.record.find(field);
  if (it == w.record.end()) Fail(w, field, "is missing");
  return *it;
}

std::string String(const Where& w, const std::string& field) {
  const Json& v = Field(w, field);
  if (!v.is_string()) Fail(w, field, "is not a string");
  return v.get<std::string>();
}

std::string OptionalString(const Where& w, const std::string& field) {
  if (!w.record.is_object()) throw DriveError(w.file + ": a record is not a JSON object");
  auto it = w.record.find(field);
  if (it == w.record.end() || it->is_null()) return "";
  if (!it->is_string()) Fail(w, field, "is not a string");
  return it->get<std::string>();
}

int64_t Int(const Where& w, const std::string& field) {
  const Json& v = Field(w, field);
  if (!v.is_number_integer()) Fail(w, field, "is not an integer");
  return v.get<int64_t>();
}

double Number(const Where& w, const std::string& field) {
  const Json& v = Field(w, field);
  if (!v.is_number()) Fail(w, field, "is not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) Fail(w, field, "is not finite");
  return d;
}

bool Bool(const Where& w, const std::string& field) {
  const Json& v = Field(w, field);
  if (!v.is_boolean()) Fail(w, field, "is not a boolean");
  return v.get<bool>();
}

std::vector<double> NumberList(const Where& w, const std::string& field) {
  const Json& v = Field(w, field);
  if (!v.is_array()) Fail(w, field, "is not a list");
  std::vector<double> out;
  out.reserve(v.size());
  for (const Json& x : v) {
    if (!x.is_number()) Fail(w, field, "has a non-numeric entry");
    const double d = x.get<double>();
    if (!std::isfinite(d)) Fail(w, field, "has a non-finite entry");
    out.push_back(d);
  }
  return out;
}

Eigen::Vector3d Vec3(const Where& w, const std::string& field) {
  const std::vector<double> v = NumberList(w, field);
  if (v.size() != 3) Fail(w, field, "must have 3 numbers, has " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

Eigen::Quaterniond Quat(const Where& w, const std::string& field) {
  const std::vector<double> v = NumberList(w, field);
  if (v.size() != 4) Fail(w, field, "must be a quaternion [w, x, y, z]");
  Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
  if (q.norm() < 1e-9) Fail(w, field, "is a zero quaternion");
  q.normalize();
  return q;
}

std::vector<std::string> StringList(const Where& w, const std::string& field) {
  const Json& v = Field(w, field);
  if (!v.is_array()) Fail(w, field, "is not a list");
  std::vector<std::string> out;
  for (const Json& x : v) {
    if (!x.is_string()) Fail(w, field, "has a non-string entry");
    out.push_back(x.get<std::string>());
  }
  return out;
}

}  // namespace mapunc::drive::json_fields
