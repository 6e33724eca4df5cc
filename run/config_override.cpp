#include "run/config_override.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>

namespace mapunc::run {

std::string WriteConfigOverride(const std::string& config_dir, const std::string& out_dir,
                                const std::string& svc, const std::string& section,
                                const std::string& key, double value) {
  YAML::Node root = YAML::LoadFile(config_dir + "/" + svc + ".yaml");
  root[section][key] = value;
  const std::string path = out_dir + "/" + svc + ".yaml";
  std::ofstream out(path);
  out << "# configs/" << svc << ".yaml as mapunc run uses it (" << section << "." << key << ": "
      << value << ")\n"
      << YAML::Dump(root) << "\n";
  return path;
}

std::string WriteRunBridgeConfig(const RunOptions& o) {
  return WriteConfigOverride(o.config_dir, o.out, "bridge", "bridge", "wait_for_subscribers_s",
                             kRunBridgeWaitS);
}

std::string WriteLockstepPredictorConfig(const RunOptions& o) {
  return WriteConfigOverride(o.config_dir, o.out, "predictor", "service", "map_wait_ms", 0.0);
}

}  // namespace mapunc::run
