// The length of a soak as people write it: "3600s", "60m", "1h", "90" (s).
#pragma once

#include <string>

namespace mapunc::run {

/// Seconds; throws ArgError (common/args.hpp) naming the text for anything
/// else (no unit other than s, m, h; not positive; not a number).
double ParseDuration(const std::string& text);

}  // namespace mapunc::run
