#include "run/json_file.hpp"

#include <exception>
#include <fstream>

namespace mapunc::run {

nlohmann::json LoadJsonOrNull(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json();
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nlohmann::json();
  }
}

}  // namespace mapunc::run
