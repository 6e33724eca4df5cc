// The statistics a soak report is made of: sequence gaps per writer, the
// per-minute windows, fault windows, and the memory growth fitted per
// process lifetime. Plain data in, numbers out.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "run/soak_record.hpp"

namespace mapunc::run {

/// Samples missing before each new one, per writer (header.producer and its
/// seq, 1, 2, ... per writer). A seq at or below the last one is a new
/// writer (a restarted service): no loss.
class SeqTracker {
 public:
  uint32_t Gap(const std::string& producer, uint32_t seq);

 private:
  std::map<std::string, uint32_t> last_;
};

struct Window {
  double from_s = 0, to_s = 0;
  bool Contains(double t) const { return t >= from_s && t < to_s; }
};

/// The full minutes of a soak; a soak shorter than a minute is one window.
std::vector<Window> MinuteWindows(double duration_s);

/// Each fault from its start to kRecoveryAllowanceS after its end (what is
/// lost while it recovers belongs to it); faults not begun are left out.
std::vector<Window> FaultWindows(const std::vector<FaultRecord>& faults, double duration_s);
constexpr double kRecoveryAllowanceS = 2.0;
bool InAny(const std::vector<Window>& windows, double t);

/// MB per hour: the least-squares slope of RSS over time within each process
/// lifetime (a restart starts a new intercept), from samples at least
/// skip_s into their lifetime (the first lifetime begins at 0). NaN when
/// fewer than two samples qualify.
double GrowthMbPerHour(const std::vector<ProcessSample>& samples, double skip_s);

}  // namespace mapunc::run
