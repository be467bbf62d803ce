#pragma once
// Where the person left the camera's view in a run's episodes, and what the policy and the
// teacher did about it: each episode's logged actions played again on ground truth
// (track_episode, procedural.hpp) give every state, and summarise_exits groups the exits
// by how they ended. It answers whether a policy lets the person out (the step before an
// exit), and whether it turns after them at once or later (the steps after it).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "follow_episode/outcome.hpp"

namespace follow::orchestrator {

/// One state of an episode played again: where the robot and the person were, what the
/// policy did from it and what the safe teacher would have done.
struct TrackStep {
  int action = -1;   ///< the policy's action from this state (0 forward, 1 left, 2 right); -1 at the last state
  int teacher = -1;  ///< the safe teacher's action from this state, on this world
  double robot_x = 0.0, robot_y = 0.0, robot_yaw = 0.0;
  double person_x = 0.0, person_y = 0.0;
  double distance = 0.0;  ///< m from the robot to the person
  double bearing = 0.0;   ///< rad off the robot's heading, left positive, in (-pi, pi]
  bool in_view = false;   ///< as the judge counts it: within the camera's field of view and the lost distance
};

/// An episode played again: its states from the reset (state 0) to the last, one more
/// than the actions taken, and how the replay's judge ended it.
struct TrackedEpisode {
  std::string world;
  std::uint32_t episode = 0;
  std::vector<TrackStep> steps;
  episode::Status status = episode::Status::kRunning;
  episode::Cause cause = episode::Cause::kNone;
  double half_fov = 0.0;  ///< rad: half the camera's horizontal field of view, as the judge took it
  int length() const { return steps.empty() ? 0 : static_cast<int>(steps.size()) - 1; }
};

/// The exits (a state out of view after one in view) that ended the same way.
struct ExitGroup {
  int exits = 0;
  int at_edge = 0;  ///< out of the field of view (the others: farther than the lost distance)
  /// The action from the last state in view, the one that let the person out, against the
  /// person's side there (toward: the turn to that side), and how often it was the teacher's.
  int before_forward = 0, before_toward = 0, before_away = 0, before_teacher = 0;
  /// The first action out of view.
  int first_forward = 0, first_toward = 0, first_away = 0;
  /// Out of view: the steps, and those where the policy took the teacher's action, by the
  /// steps since the exit: 0, 1-2, 3-5, 6 and more.
  std::array<int, 4> steps{}, agreed{};
  int toward = 0;     ///< out-of-view steps turning toward the person's side at that step
  int turn_pairs = 0; ///< out-of-view steps whose action and the one before are both turns
  int reversals = 0;  ///< ... of which one is left and the other right
  int run_steps() const { return steps[0] + steps[1] + steps[2] + steps[3]; }
};

struct ExitSummary {
  int episodes = 0;
  int lost_episodes = 0;  ///< ended with the person lost
  ExitGroup found;        ///< the person in view again before the episode ended
  ExitGroup lost;         ///< the episode ended with the person lost, out of view since this exit
  ExitGroup ended;        ///< the episode ended otherwise while out of view (a collision, its last step)
};

/// Index into ExitGroup::steps for a step `since` steps after the exit.
int exit_bucket(int since);

/// Adds the exits of `e` to `s`.
void add_exits(ExitSummary& s, const TrackedEpisode& e);
ExitSummary summarise_exits(const std::vector<TrackedEpisode>& episodes);

/// exits.md's body: a table a group a row, and what its columns mean.
std::string exits_markdown(const ExitSummary& s);
/// exits.csv's lines: a header, then a line for every state of every episode.
std::string exits_csv(const std::vector<TrackedEpisode>& episodes);

}  // namespace follow::orchestrator
