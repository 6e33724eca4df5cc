// A JSON file another process wrote (an evaluation, the bridge's summary).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mapunc::run {

/// The parsed file; null when it is missing or does not parse (the caller
/// reports the step that should have written it).
nlohmann::json LoadJsonOrNull(const std::string& path);

}  // namespace mapunc::run
