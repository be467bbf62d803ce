#pragma once
// The episodes of one environment, as a pure state machine: RESET (said again every
// second until every node of the environment has handled it: a node that joined late may
// have missed it, and a repeat before START changes nothing), then START, then the wait for
// the episode's metrics. No DDS and no clock of its own: the time is handed in, so tests
// drive it with a fake one.
#include <chrono>
#include <cstdint>
#include <vector>

#include "follow_episode/reset_gate.hpp"

namespace follow::orchestrator {

using Clock = std::chrono::steady_clock;
using Time = Clock::time_point;

/// What one environment hears of one node: its last heartbeat on that environment's
/// status topic.
struct NodeView {
  int node = 0;              ///< the node's index in the run
  bool heard = false;        ///< a heartbeat of its current process, its readers connected
  bool reset_done = false;   ///< it handled a RESET (resets_handled > 0)...
  episode::EpisodeKey key;   ///< ...of this episode and attempt
  std::uint32_t step = 0;    ///< steps of its current episode, as last reported
  Time last_heartbeat{};
};

enum class Phase { kIdle, kResetting, kRunning };

/// What to write on the environment's episode_control topic now.
struct EnvCommand {
  enum class Kind { kNone, kReset, kStart };
  Kind kind = Kind::kNone;
  episode::EpisodeKey key;
};

class Sequencer {
 public:
  explicit Sequencer(std::chrono::duration<double> resend = std::chrono::seconds(1)) : resend_period_(resend) {}

  Phase phase() const { return phase_; }
  const episode::EpisodeKey& key() const { return key_; }
  /// Attempts of this episode that stalled.
  int stalls() const { return stalls_; }
  /// When the RESET of this episode and attempt was first said.
  Time reset_since() const { return reset_since_; }

  /// A new episode, its first attempt: RESET.
  void begin(std::uint32_t episode, Time now);
  /// The episode is abandoned and runs again as its next attempt.
  void retry(Time now);
  /// RESET until every view reports this episode and attempt handled, then START once.
  EnvCommand advance(Time now, const std::vector<NodeView>& views);
  /// An episode's metrics arrived: true (and idle again) when they are of this attempt;
  /// an abandoned attempt's are ignored.
  bool finish(const episode::EpisodeKey& key);

  /// A running episode's progress, the sum of its nodes' steps: true when it has gone
  /// `timeout` without changing (it stalled; counted).
  bool stalled(Time now, const std::vector<NodeView>& views, std::chrono::duration<double> timeout);
  void clear_stalls() { stalls_ = 0; }
  /// Nothing could step or reset meanwhile (the graph was being mended): the stall and
  /// RESET clocks start again.
  void restart_clocks(Time now) { progress_at_ = reset_since_ = now; }

 private:
  void reset(Time now);

  std::chrono::duration<double> resend_period_;
  Phase phase_ = Phase::kIdle;
  episode::EpisodeKey key_;
  Time resend_{}, reset_since_{}, progress_at_{};
  std::uint64_t progress_ = 0;
  int stalls_ = 0;
};

}  // namespace follow::orchestrator
