// For the tests that run `mapunc` and the services as processes: where they
// are, whether one is missing (a failure, never a skip: they are build
// dependencies of the test), and which processes still run.
#pragma once

#include <dirent.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tools/command_registry.hpp"

namespace mapunc::testing {

inline const std::string kMapunc = std::string(MAPUNC_BIN_DIR) + "/mapunc";

inline std::string MissingService() {
  for (const char* s : {"mapunc", "mapunc-bridge", "mapunc-mapper", "mapunc-predictor"})
    if (::access((std::string(MAPUNC_BIN_DIR) + "/" + s).c_str(), X_OK) != 0) return s;
  return "";
}

/// `mapunc NAME ARGS...` in this process (the registered command).
inline int CommandInProcess(const std::string& name, std::vector<std::string> args) {
  args.insert(args.begin(), name);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return tools::Commands().at(name).run(static_cast<int>(args.size()), argv.data());
}

inline int Shell(const std::string& cmd) { return std::system(cmd.c_str()); }

// Processes (other than us) whose command line mentions `needle`.
inline std::vector<std::string> ProcessesWith(const std::string& needle) {
  std::vector<std::string> found;
  DIR* d = ::opendir("/proc");
  if (!d) return found;
  while (dirent* e = ::readdir(d)) {
    const std::string pid = e->d_name;
    if (pid.empty() || !std::isdigit(static_cast<unsigned char>(pid[0]))) continue;
    if (std::stoi(pid) == ::getpid()) continue;
    std::ifstream f("/proc/" + pid + "/cmdline");
    std::string cmd((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    for (auto& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(needle) != std::string::npos) found.push_back(pid + ": " + cmd);
  }
  ::closedir(d);
  return found;
}

}  // namespace mapunc::testing
