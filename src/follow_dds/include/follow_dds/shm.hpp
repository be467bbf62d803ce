#pragma once
// Fast DDS's shared-memory files that no live process holds any more. A participant on the
// shared-memory transport maps an 8 MiB segment in /dev/shm (and opens a port: a small
// segment, its lock and its mutex); it unlinks them as it is deleted, but a process killed
// by SIGKILL, or one that crashes, leaves them behind in tmpfs, that is in RAM. Each file
// has an "_el" lock file beside it that its live owner holds locked (flock), which is how
// Fast DDS's own `fastdds shm clean` tells a stale one from one in use; this does the same.
#include <chrono>
#include <cstdint>
#include <filesystem>

namespace follow::dds {

struct StaleShm {
  int segments = 0;          ///< participants' segments removed
  int ports = 0;             ///< ports removed
  std::uintmax_t bytes = 0;  ///< what they held
};

/// Removes from `dir` every Fast DDS segment and port whose "_el" lock no process holds,
/// and every unicast port with no lock file at all (no listener holds it; a new listener
/// given its number was never heard; multicast ports, opened shared, have no lock and are
/// left alone), older than `min_age` (a participant being
/// created opens its lock file a moment before it locks it: one that young is left alone).
/// Files of other programs and files it cannot read are skipped, never an error.
StaleShm remove_stale_shm(const std::filesystem::path& dir = "/dev/shm",
                          std::chrono::seconds min_age = std::chrono::seconds(10));

}  // namespace follow::dds
