#include "common/config_reader.hpp"

#include <cmath>
#include <sstream>

namespace mapunc {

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
      children_(std::make_shared<std::vector<ConfigReader>>()) {}

std::string ConfigReader::PathOf(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

ConfigError ConfigReader::Error(const std::string& key, const std::string& what) const {
  return ConfigError(state_->origin + ": " + PathOf(key) + ": " + what);
}

bool ConfigReader::Has(const std::string& key) const { return node_[key].IsDefined(); }

YAML::Node ConfigReader::Required(const std::string& key) {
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
    const std::string key = it->first.as<std::string>();
    if (!read_->count(key)) throw Error(key, "unknown key");
  }
  for (const auto& c : *children_) c.Finish();
}

}  // namespace mapunc
