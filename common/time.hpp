// Clocks in int64 nanoseconds, as every message carries them.
#pragma once

#include <chrono>
#include <cstdint>

namespace mapunc {

/// Wall-clock time (system_clock) in nanoseconds since the Unix epoch.
inline int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
/// Monotonic time in nanoseconds (for rates and durations).
inline int64_t MonoNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Mean rate of n events from the first at first_ns to the last at last_ns:
/// (n - 1) / (last - first) in Hz, 0 with fewer than two events or no span.
inline double MeanRateHz(uint64_t n, int64_t first_ns, int64_t last_ns) {
  return n >= 2 && last_ns > first_ns
             ? static_cast<double>(n - 1) * 1e9 / static_cast<double>(last_ns - first_ns)
             : 0.0;
}

}  // namespace mapunc
