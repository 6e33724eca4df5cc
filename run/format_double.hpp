// One number through a printf format ("%.1f"), for the run's messages and table.
#pragma once

#include <cstdio>
#include <string>

namespace mapunc::run {

inline std::string FormatDouble(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), format, v);
  return b;
}

}  // namespace mapunc::run
