// Clean shutdown on SIGINT/SIGTERM: the handler only sets a flag; service loops
// poll it (Inbox::WaitFor with a short timeout, or SleepUnlessShutdown) and
// leave their loop, so RAII tears the DDS entities down in order.
#pragma once

#include <chrono>

namespace mapunc::dds {

/// Installs SIGINT/SIGTERM handlers that request shutdown. A second signal of
/// the same kind while shutting down restores the default action (so a stuck
/// process can still be interrupted).
void InstallShutdownHandlers();
bool ShutdownRequested();
void RequestShutdown();
/// Sleeps for `duration` unless shutdown is requested meanwhile (checked at
/// least every 20 ms). Returns false if shutdown was requested.
bool SleepUnlessShutdown(std::chrono::nanoseconds duration);

}  // namespace mapunc::dds
