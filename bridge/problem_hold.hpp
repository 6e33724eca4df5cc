// The bridge's health from its replay problems (items skipped, lockstep
// timeouts): DEGRADED from a new problem until `hold_ns` has passed without
// another, then OK again. A fault that has passed is not reported for ever
// (a soak's corrupt window once left the bridge DEGRADED for the rest of the
// run).
#pragma once

#include <cstdint>
#include <optional>

namespace mapunc::bridge {

class ProblemHold {
 public:
  explicit ProblemHold(int64_t hold_ns) : hold_ns_(hold_ns) {}

  /// `problems`: the replay's running count; `now_ns`: a monotonic clock.
  /// Returns true at each new problem (DEGRADED, with its new count), false
  /// when the state becomes OK again, nothing otherwise.
  std::optional<bool> Update(int64_t problems, int64_t now_ns) {
    if (problems != problems_) {
      problems_ = problems;
      last_problem_ns_ = now_ns;
      degraded_ = true;
      return true;
    }
    if (degraded_ && now_ns - last_problem_ns_ >= hold_ns_) {
      degraded_ = false;
      return false;
    }
    return std::nullopt;
  }
  bool degraded() const { return degraded_; }

 private:
  int64_t hold_ns_;
  int64_t problems_ = 0;
  int64_t last_problem_ns_ = 0;
  bool degraded_ = false;
};

}  // namespace mapunc::bridge
