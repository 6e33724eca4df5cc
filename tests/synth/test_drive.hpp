// Helpers shared by the synth tests: a scratch directory and small drives.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "synth/drive_generator.hpp"

namespace mapunc::synth::testing {

/// A fresh directory of this process (tests of several builds may run at once).
inline std::filesystem::path ScratchDir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("mapunc_synth_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p;
}

inline nlohmann::json LoadJson(const std::filesystem::path& p) {
  std::ifstream f(p);
  if (!f) throw std::runtime_error("cannot open " + p.string());
  return nlohmann::json::parse(f);
}

inline std::string ReadBytes(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace mapunc::synth::testing
