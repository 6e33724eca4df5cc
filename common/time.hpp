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

}  // namespace mapunc
