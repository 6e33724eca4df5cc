// A whole text file as a string ("" when it cannot be read): what the command tests
// check in a program's log, configuration or output.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace mapunc::testing {

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace mapunc::testing
