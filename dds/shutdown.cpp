#include "dds/shutdown.hpp"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <thread>

namespace mapunc::dds {
namespace {

std::atomic<bool> g_shutdown{false};
static_assert(std::atomic<bool>::is_always_lock_free, "flag must be usable in a signal handler");

extern "C" void OnSignal(int sig) {
  if (g_shutdown.exchange(true)) std::signal(sig, SIG_DFL);
}

}  // namespace

void InstallShutdownHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool ShutdownRequested() { return g_shutdown.load(); }

void RequestShutdown() { g_shutdown.store(true); }

bool SleepUnlessShutdown(std::chrono::nanoseconds duration) {
  using clock = std::chrono::steady_clock;
  const auto end = clock::now() + duration;
  constexpr auto kSlice = std::chrono::milliseconds(20);
  while (!ShutdownRequested()) {
    const auto now = clock::now();
    if (now >= end) return true;
    std::this_thread::sleep_for(std::min<clock::duration>(end - now, kSlice));
  }
  return false;
}

}  // namespace mapunc::dds
