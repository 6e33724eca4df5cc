// Fast DDS shared-memory files left in /dev/shm by processes that died
// without cleaning up (SIGKILL, a crash): each killed bridge left ~78 MB, never
// reclaimed. Two kinds, and how a dead owner is recognised:
//   fastrtps_<id>, fastrtps_port<N> (SHM transport segments, with
//   sem.fastrtps_port<N>_mutex): the owner holds an flock on <file>_el for
//   as long as it lives; a lock that can be taken has no owner;
//   fast_datasharing_<GUID prefix>_<entity> (data-sharing pools, which Fast
//   DDS 2.9's own `fastdds shm clean` leaves): bytes 4-5 of the GUID prefix are
//   the low 16 bits of the writer's pid; no live process with them, no owner.
// Only files whose owner is shown dead are removed; a file of a live process,
// or one that cannot be judged, is kept.
#pragma once

#include <cstdint>
#include <string>

namespace mapunc::dds {

struct ShmCleanup {
  int files_removed = 0;
  uint64_t bytes_removed = 0;
};

/// Removes the stale Fast DDS files in `dir` (default /dev/shm).
ShmCleanup RemoveStaleShmFiles(const std::string& dir = "/dev/shm");

/// Files this process creates from now on are not readable by others
/// (umask |= 007).
void RestrictNewFilesToUserAndGroup();

/// Takes every permission for other users off the Fast DDS files in `dir`
/// owned by this process's user. Fast DDS creates data-sharing pools 0644
/// whatever the umask, so every user could read camera frames from /dev/shm;
/// the participant calls this after creating each endpoint.
void RestrictOwnShmFiles(const std::string& dir = "/dev/shm");

}  // namespace mapunc::dds
