#pragma once
// When an episode ends, and why: the termination state machine of one episode.
//
// Failure: the person is lost (farther than lost_distance, or outside the camera's
// horizontal field of view) for lost_steps_limit steps in a row, or the robot touches a
// wall, an obstacle or the person. Success: max_steps steps without failure.
#include <cmath>
#include <cstdint>
#include <string_view>

#include "follow_episode/outcome.hpp"
#include "reward_monitor/reward.hpp"

namespace follow::reward {

using episode::Cause;
using episode::parse_cause;
using episode::Status;
using episode::to_string;

/// What the robot touched during the step, the most severe first.
enum class Contact : std::uint8_t { kNone, kWall, kObstacle, kPerson };


using episode::TerminationParams;

/// Throws std::invalid_argument naming the first parameter out of range.
void validate(const TerminationParams& params);

struct Verdict {
  int step = 0;             ///< 1 for the episode's first step
  bool person_in_view = false;
  int lost_steps = 0;       ///< consecutive steps lost, this one included
  Status status = Status::kRunning;
  Cause cause = Cause::kNone;
  bool finished() const { return status != Status::kRunning; }
};

class EpisodeJudge {
 public:
  explicit EpisodeJudge(const TerminationParams& params);
  /// Starts a new episode.
  void reset();
  /// Judges the next step from its reward geometry and contact. After the episode has
  /// finished, returns the final verdict again without counting a step.
  Verdict judge(const RewardTerms& terms, Contact contact);
  /// Ends the episode now (the run stops it); a finished episode keeps its verdict.
  Verdict abort();
  const Verdict& last() const { return last_; }
  /// Whether the person at this geometry counts as seen.
  bool in_view(const RewardTerms& terms) const;

 private:
  TerminationParams params_;
  Verdict last_;
};

}  // namespace follow::reward
