// A supervisor's "go": with --start-on-signal the bridge replays only after
// SIGUSR1. `mapunc run` sends it once its own recorder has matched every
// bridge writer, so the recording holds the drive from its first sample; the
// bridge's subscriber wait alone cannot know that one particular reader (the
// recorder, under load the last to finish discovery) is there yet.
#pragma once

namespace mapunc::bridge {

/// Installs the SIGUSR1 handler. Call before any writer exists, so no
/// supervisor can see the bridge (and signal it) while SIGUSR1 still kills.
void InstallStartSignalHandler();
/// True once SIGUSR1 has arrived.
bool StartSignalled();
/// Waits up to `seconds` for SIGUSR1 (or a shutdown request); true when it came.
bool WaitForStartSignal(double seconds);

}  // namespace mapunc::bridge
