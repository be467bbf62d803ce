#pragma once
// The one rule every node applies to an episode's RESET. The orchestrator says RESET again
// (every second) until every node of the environment has handled it, so that a node that
// joined late still hears it; a repeat must change nothing, or it would throw away the
// episode's first parts.
#include <cstdint>
#include <optional>

namespace follow::episode {

/// An episode of a run, and which attempt of it (an attempt interrupted by a failed node
/// runs again as the next attempt).
struct EpisodeKey {
  std::uint32_t episode = 0;
  std::uint32_t attempt = 0;
  friend bool operator==(const EpisodeKey& a, const EpisodeKey& b) {
    return a.episode == b.episode && a.attempt == b.attempt;
  }
  friend bool operator!=(const EpisodeKey& a, const EpisodeKey& b) { return !(a == b); }
};

class ResetGate {
 public:
  /// A RESET of `key` arrived: true when it starts a new episode (and it is counted),
  /// false when it repeats the last one handled.
  bool accept(EpisodeKey key) {
    if (last_ && *last_ == key) return false;
    last_ = key;
    ++handled_;
    return true;
  }
  /// RESETs handled (repeats not counted): what a node's heartbeat reports.
  std::uint32_t handled() const { return handled_; }
  /// The episode of the last RESET handled, if any.
  const std::optional<EpisodeKey>& current() const { return last_; }
  /// A message of `key` belongs to the episode of the last RESET.
  bool is_current(EpisodeKey key) const { return last_ && *last_ == key; }

 private:
  std::optional<EpisodeKey> last_;
  std::uint32_t handled_ = 0;
};

}  // namespace follow::episode
