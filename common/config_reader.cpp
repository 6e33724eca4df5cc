#include "common/config_reader.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace mapunc {
namespace {

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// yaml-cpp keeps every pair of a mapping, duplicates included, while lookups find the first:
// a key written twice would silently drop one of its values.
void RejectDuplicateKeys(const YAML::Node& map, const std::string& origin,
                         const std::string& path) {
  std::map<std::string, int> seen;  // key -> line (1-based)
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string key = it->first.Scalar();
    const int line = it->first.Mark().line + 1;
    const auto [where, fresh] = seen.emplace(key, line);
    if (!fresh)
      throw ConfigError(origin + ": " + (path.empty() ? key : path + "." + key) +
                        ": duplicate key (lines " + std::to_string(where->second) + " and " +
                        std::to_string(line) + ")");
  }
}

}  // namespace

ConfigReader ConfigReader::FromFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the configuration file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": invalid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(path + ": the top level must be a mapping");
  return ConfigReader(std::make_shared<State>(State{path}), root, "");
}

ConfigReader ConfigReader::FromString(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": invalid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(origin + ": the top level must be a mapping");
  return ConfigReader(std::make_shared<State>(State{origin}), root, "");
}

ConfigReader::ConfigReader(std::shared_ptr<State> state, YAML::Node node, std::string path)
    : state_(std::move(state)),
      node_(std::move(node)),
      path_(std::move(path)),
      read_(std::make_shared<std::set<std::string>>()),
      asked_(std::make_shared<std::set<std::string>>()),
      children_(std::make_shared<std::vector<ConfigReader>>()) {
  if (node_.IsMap()) RejectDuplicateKeys(node_, state_->origin, path_);
}

std::string ConfigReader::PathOf(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

ConfigError ConfigReader::Error(const std::string& key, const std::string& what) const {
  return ConfigError(state_->origin + ": " + PathOf(key) + ": " + what);
}

bool ConfigReader::Has(const std::string& key) const {
  asked_->insert(key);
  return node_[key].IsDefined();
}

YAML::Node ConfigReader::Required(const std::string& key) {
  asked_->insert(key);
  YAML::Node n = node_[key];
  if (!n.IsDefined()) throw Error(key, "missing required key");
  if (n.IsNull()) throw Error(key, "has no value");
  read_->insert(key);
  return n;
}

ConfigReader ConfigReader::Child(const std::string& key) {
  YAML::Node n = Required(key);
  if (!n.IsMap()) throw Error(key, "must be a mapping");
  ConfigReader child(state_, n, PathOf(key));
  children_->push_back(child);
  return child;
}

std::vector<ConfigReader> ConfigReader::ChildList(const std::string& key) {
  YAML::Node n = Required(key);
  if (!n.IsSequence()) throw Error(key, "must be a list");
  std::vector<ConfigReader> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw Error(k, "must be a mapping");
    ConfigReader child(state_, n[i], PathOf(k));
    children_->push_back(child);
    out.push_back(child);
  }
  return out;
}

std::string ConfigReader::String(const std::string& key) {
  YAML::Node n = Required(key);
  if (!n.IsScalar()) throw Error(key, "must be a string");
  return n.as<std::string>();
}

std::string ConfigReader::Enum(const std::string& key, const std::vector<std::string>& allowed) {
  const std::string v = String(key);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::ostringstream os;
  os << "'" << v << "' is not one of";
  for (const auto& a : allowed) os << " " << a;
  throw Error(key, os.str());
}

bool ConfigReader::Bool(const std::string& key) {
  YAML::Node n = Required(key);
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  throw Error(key, "'" + (n.IsScalar() ? n.Scalar() : std::string("<non-scalar>")) +
                       "' is not a boolean (true/false)");
}

double ConfigReader::Double(const std::string& key, double min, double max) {
  YAML::Node n = Required(key);
  double v = 0.0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw Error(
        key, "'" + (n.IsScalar() ? n.Scalar() : std::string("<non-scalar>")) + "' is not a number");
  }
  if (!std::isfinite(v) || v < min || v > max) {
    std::ostringstream os;
    os << n.Scalar() << " is out of range [" << min << ", " << max << "]";
    throw Error(key, os.str());
  }
  return v;
}

int ConfigReader::Int(const std::string& key, int min, int max) {
  YAML::Node n = Required(key);
  long long v = 0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    throw Error(key, "'" + (n.IsScalar() ? n.Scalar() : std::string("<non-scalar>")) +
                         "' is not an integer");
  }
  if (v < min || v > max) {
    std::ostringstream os;
    os << v << " is out of range [" << min << ", " << max << "]";
    throw Error(key, os.str());
  }
  return static_cast<int>(v);
}

std::vector<std::string> ConfigReader::StringList(const std::string& key) {
  YAML::Node n = Required(key);
  if (!n.IsSequence()) throw Error(key, "must be a list");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) throw Error(key + "[" + std::to_string(i) + "]", "must be a string");
    out.push_back(n[i].as<std::string>());
  }
  return out;
}

std::vector<double> ConfigReader::DoubleList(const std::string& key, double min, double max) {
  YAML::Node n = Required(key);
  if (!n.IsSequence()) throw Error(key, "must be a list");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    double v = 0.0;
    try {
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
      throw Error(k, "is not a number");
    }
    if (!std::isfinite(v) || v < min || v > max) {
      std::ostringstream os;
      os << v << " is out of range [" << min << ", " << max << "]";
      throw Error(k, os.str());
    }
    out.push_back(v);
  }
  return out;
}

void ConfigReader::Finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    // A key that is itself a list or a mapping ("? {a: 1}: x") is no name this
    // reader could have asked for (found by fuzzing: it escaped as yaml-cpp's
    // bad conversion instead of an error naming the file).
    if (!it->first.IsScalar())
      throw ConfigError(state_->origin + ": " + (path_.empty() ? "" : path_ + ": ") + "line " +
                        std::to_string(it->first.Mark().line + 1) +
                        ": a key must be a plain name, not a list or mapping");
    const std::string key = it->first.Scalar();
    if (read_->count(key)) continue;
    // The nearest key this mapping knows, so a typo names its fix.
    std::string nearest;
    size_t best = std::max<size_t>(2, key.size() / 3) + 1;
    for (const auto& known : *asked_)
      if (const size_t d = EditDistance(key, known); d < best && !node_[known].IsDefined())
        best = d, nearest = known;
    throw Error(key,
                nearest.empty() ? "unknown key" : "unknown key (did you mean '" + nearest + "'?)");
  }
  for (const auto& c : *children_) c.Finish();
}

}  // namespace mapunc
