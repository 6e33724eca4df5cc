// A tiny, strict argument parser shared by the tools and services:
// "--flag value" / "--flag=value" / boolean "--flag"; unknown flags are errors.
// Every program also takes, without declaring them: --help / -h (Help()), --version (prints
// "<program> <version>" and exits 0; where a program declares a value flag "version" — a
// drive's table version — "--version V" is that value and "--version" alone still prints) and
// --log-level debug|info|warn|error (the level of common/log.hpp, and of Fast DDS's messages routed
// into it).
#pragma once

#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mapunc {

class ArgError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The project's version (CMake's PROJECT_VERSION).
const char* Version();

/// What a program prints and returns when it stops on an exception: "PROGRAM: error: MESSAGE"
/// on stderr; exit status 2 for a usage error (ArgError), 1 for anything else.
int ReportFailure(const std::string& program, const std::exception& e);

/// A program's main in one line: returns `body()`, or what ReportFailure returns when it
/// throws (a bad option or configuration is said, not aborted on).
template <typename Body>
int RunOrReportFailure(const std::string& program, Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    return ReportFailure(program, e);
  }
}

class Args {
 public:
  /// `value_flags` take a value (may repeat); `bool_flags` do not.
  Args(int argc, char** argv, const std::vector<std::string>& value_flags,
       const std::vector<std::string>& bool_flags);

  bool Help() const { return help_; }
  bool Has(const std::string& flag) const;
  std::string Get(const std::string& flag, const std::string& fallback = "") const;
  std::string Required(const std::string& flag) const;
  std::vector<std::string> All(const std::string& flag) const;
  double Double(const std::string& flag, double fallback) const;
  int Int(const std::string& flag, int fallback) const;
  const std::vector<std::string>& Positional() const { return positional_; }

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

}  // namespace mapunc
