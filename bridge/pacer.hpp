// Maps recorded time onto the monotonic clock: rate 1 real time, 2 twice as
// fast, 0 no waiting. Deadlines are absolute from an anchor, so sleeping
// never accumulates drift; Reanchor() after a pause (lockstep wait, a scene
// change) so the replay does not rush to catch up.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>

namespace mapunc::bridge {

class Pacer {
 public:
  /// `sleep` sleeps for a duration and returns false when the replay should stop.
  using SleepFn = std::function<bool(std::chrono::nanoseconds)>;
  Pacer(double rate, SleepFn sleep);

  /// Recorded time `sim_ns` happens now.
  void Reanchor(int64_t sim_ns);
  /// Monotonic time at which `sim_ns` is due.
  int64_t DueMonoNs(int64_t sim_ns) const;
  /// Sleeps until `sim_ns` is due. False if asked to stop.
  bool WaitFor(int64_t sim_ns);
  bool unpaced() const { return rate_ <= 0.0; }

 private:
  double rate_;
  SleepFn sleep_;
  int64_t anchor_sim_ns_ = 0;
  int64_t anchor_mono_ns_ = 0;
};

}  // namespace mapunc::bridge
