#include "bridge/pacer.hpp"

#include <cmath>

#include "common/time.hpp"

namespace mapunc::bridge {

Pacer::Pacer(double rate, SleepFn sleep) : rate_(rate), sleep_(std::move(sleep)) {
  anchor_mono_ns_ = MonoNowNs();
}

void Pacer::Reanchor(int64_t sim_ns) {
  anchor_sim_ns_ = sim_ns;
  anchor_mono_ns_ = MonoNowNs();
}

int64_t Pacer::DueMonoNs(int64_t sim_ns) const {
  if (unpaced()) return anchor_mono_ns_;
  return anchor_mono_ns_ +
         static_cast<int64_t>(std::llround(static_cast<double>(sim_ns - anchor_sim_ns_) / rate_));
}

bool Pacer::WaitFor(int64_t sim_ns) {
  if (unpaced()) return true;
  const int64_t due = DueMonoNs(sim_ns);
  const int64_t now = MonoNowNs();
  if (due <= now) return true;
  return sleep_(std::chrono::nanoseconds(due - now));
}

}  // namespace mapunc::bridge
