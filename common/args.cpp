#include "common/args.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace mapunc {

Args::Args(int argc, char** argv, const std::vector<std::string>& value_flags,
           const std::vector<std::string>& bool_flags) {
  auto is = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    std::string value;
    bool has_value = false;
    const auto eq = a.find('=');
    if (eq != std::string::npos) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      has_value = true;
    }
    const std::string name = a.substr(2);
    if (is(bool_flags, name)) {
      if (has_value) throw ArgError("--" + name + " takes no value");
      values_[name].push_back("true");
    } else if (is(value_flags, name)) {
      if (!has_value) {
        if (i + 1 >= argc) throw ArgError("--" + name + " needs a value");
        value = argv[++i];
      }
      values_[name].push_back(value);
    } else {
      throw ArgError("unknown option --" + name + " (see --help)");
    }
  }
}

bool Args::Has(const std::string& flag) const { return values_.count(flag) > 0; }

std::string Args::Get(const std::string& flag, const std::string& fallback) const {
  auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second.back();
}

std::string Args::Required(const std::string& flag) const {
  auto it = values_.find(flag);
  if (it == values_.end()) throw ArgError("--" + flag + " is required (see --help)");
  return it->second.back();
}

std::vector<std::string> Args::All(const std::string& flag) const {
  auto it = values_.find(flag);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

double Args::Double(const std::string& flag, double fallback) const {
  if (!Has(flag)) return fallback;
  const std::string s = Get(flag);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(v))
    throw ArgError("--" + flag + ": '" + s + "' is not a number");
  return v;
}

int Args::Int(const std::string& flag, int fallback) const {
  if (!Has(flag)) return fallback;
  const std::string s = Get(flag);
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0')
    throw ArgError("--" + flag + ": '" + s + "' is not an integer");
  return static_cast<int>(v);
}

}  // namespace mapunc
