#include "common/args.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/log.hpp"

namespace mapunc {

const char* Version() { return MAPUNC_VERSION; }

int ReportFailure(const std::string& program, const std::exception& e) {
  std::fprintf(stderr, "%s: error: %s\n", program.c_str(), e.what());
  return dynamic_cast<const ArgError*>(&e) ? 2 : 1;
}

namespace {
// "mapunc-mapper" for a service, "mapunc" for the tool and its subcommands (argv[0] is then
// the subcommand's name).
std::string ProgramName(const char* argv0) {
  std::string name = argv0 ? argv0 : "";
  if (const auto slash = name.rfind('/'); slash != std::string::npos) name = name.substr(slash + 1);
  return name.rfind("mapunc", 0) == 0 ? name : "mapunc";
}
}  // namespace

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
    // "--version V" where the program takes a value for it (a drive's table version) is that
    // value; "--version" alone prints the program's version.
    const bool version_value = a == "--version" && is(value_flags, "version") && i + 1 < argc &&
                               std::string(argv[i + 1]).rfind("--", 0) != 0;
    if (a == "--version" && !version_value) {
      std::printf("%s %s\n", ProgramName(argc > 0 ? argv[0] : nullptr).c_str(), Version());
      std::exit(0);
    }
    if (a == "--log-level" || a.rfind("--log-level=", 0) == 0) {
      std::string level = a.size() > 11 ? a.substr(12) : "";
      if (a.size() == 11) {
        if (i + 1 >= argc) throw ArgError("--log-level needs a value (debug info warn error)");
        level = argv[++i];
      }
      try {
        SetLogLevel(ParseLogLevel(level));
      } catch (const std::invalid_argument& e) {
        throw ArgError(std::string("--log-level: ") + e.what());
      }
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
