// Typed, strict reading of YAML configuration.
//
// Every getter names its key; a missing key, a wrong type or an out-of-range
// value throws ConfigError whose message carries the file and the full key
// path ("configs/mapper.yaml: mapper.bev.cell_size_m: ..."). Finish() rejects
// keys nobody read, naming the nearest key the reader asked for, so typos never pass
// silently; a key written twice in one mapping is an error too. Exceptions are used because
// configuration is read once, at startup.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace mapunc {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigReader {
 public:
  /// Loads a YAML file whose top level is a mapping.
  static ConfigReader FromFile(const std::string& path);
  /// Parses YAML text; `origin` names it in messages.
  static ConfigReader FromString(const std::string& text, const std::string& origin);

  bool Has(const std::string& key) const;
  ConfigReader Child(const std::string& key);  // a required nested mapping
  /// A required list of mappings ("key[2].name" in messages).
  std::vector<ConfigReader> ChildList(const std::string& key);
  std::string String(const std::string& key);
  std::string Enum(const std::string& key, const std::vector<std::string>& allowed);
  bool Bool(const std::string& key);
  double Double(const std::string& key, double min, double max);
  int Int(const std::string& key, int min, int max);
  std::vector<std::string> StringList(const std::string& key);
  std::vector<double> DoubleList(const std::string& key, double min, double max);

  /// Throws if this mapping (and, recursively, children) has keys not read.
  void Finish() const;

  /// The file the configuration came from.
  const std::string& origin() const { return state_->origin; }
  /// Builds an error naming file and key path.
  ConfigError Error(const std::string& key, const std::string& what) const;

 private:
  struct State {
    std::string origin;
  };
  ConfigReader(std::shared_ptr<State> state, YAML::Node node, std::string path);
  YAML::Node Required(const std::string& key);
  std::string PathOf(const std::string& key) const;

  std::shared_ptr<State> state_;
  YAML::Node node_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> read_;
  std::shared_ptr<std::set<std::string>> asked_;  // every key looked up, present or not
  std::shared_ptr<std::vector<ConfigReader>> children_;
};

}  // namespace mapunc
