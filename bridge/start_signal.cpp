#include "bridge/start_signal.hpp"

#include <atomic>
#include <chrono>
#include <csignal>

#include "dds/shutdown.hpp"

namespace mapunc::bridge {
namespace {

std::atomic<bool> g_started{false};
static_assert(std::atomic<bool>::is_always_lock_free, "flag must be usable in a signal handler");

extern "C" void OnStartSignal(int) { g_started.store(true); }

}  // namespace

void InstallStartSignalHandler() {
  struct sigaction sa {};
  sa.sa_handler = OnStartSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGUSR1, &sa, nullptr);
}

bool StartSignalled() { return g_started.load(); }

bool WaitForStartSignal(double seconds) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(seconds));
  while (!StartSignalled()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    if (!dds::SleepUnlessShutdown(std::chrono::milliseconds(10))) return false;
  }
  return true;
}

}  // namespace mapunc::bridge
