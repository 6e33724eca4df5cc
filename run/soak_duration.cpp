#include "run/soak_duration.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "common/args.hpp"

namespace mapunc::run {

double ParseDuration(const std::string& text) {
  const auto bad = [&text](const std::string& why) {
    return ArgError("--duration '" + text + "': " + why + " (write it like 3600s, 60m or 1h)");
  };
  if (text.empty()) throw bad("empty");
  double unit = 1.0;
  std::string number = text;
  switch (text.back()) {
    case 's':
      unit = 1.0;
      number.pop_back();
      break;
    case 'm':
      unit = 60.0;
      number.pop_back();
      break;
    case 'h':
      unit = 3600.0;
      number.pop_back();
      break;
    default:
      if (!std::isdigit(static_cast<unsigned char>(text.back()))) throw bad("unknown unit");
  }
  if (number.empty() || !(std::isdigit(static_cast<unsigned char>(number[0])) || number[0] == '.'))
    throw bad("not a number");
  char* end = nullptr;
  const double v = number.empty() ? 0.0 : std::strtod(number.c_str(), &end);
  if (number.empty() || end != number.c_str() + number.size() || !std::isfinite(v))
    throw bad("not a number");
  if (!(v > 0.0)) throw bad("must be positive");
  return v * unit;
}

}  // namespace mapunc::run
