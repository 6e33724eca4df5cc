// Runs a node.js script of the Foxglove-compatibility tests (tests/recording/node/)
// with the npm packages the `foxglove_npm` ctest fixture installed into the
// build tree (NODE_PATH), capturing its exit status, stdout and stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace mapunc::testing {

struct NodeResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string NodeScript(const std::string& name) {
  return std::string(MAPUNC_SOURCE_DIR) + "/tests/recording/node/" + name;
}

/// `node SCRIPT ARGS...` (arguments quoted for the shell).
inline NodeResult RunNode(const std::string& script, const std::vector<std::string>& args) {
  const std::string base =
      ::testing::TempDir() + "/node_" + std::to_string(::getpid()) + "_" + std::to_string(rand());
  std::string cmd =
      "NODE_PATH='" + std::string(MAPUNC_NODE_DIR) + "/node_modules' node '" + script + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " > '" + base + ".out' 2> '" + base + ".err'";
  const int rc = std::system(cmd.c_str());
  NodeResult r;
  r.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  auto slurp = [](const std::string& path) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

}  // namespace mapunc::testing
