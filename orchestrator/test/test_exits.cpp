#include <gtest/gtest.h>

#include <algorithm>

#include "orchestrator/exits.hpp"

namespace follow::orchestrator {
namespace {

using episode::Cause;
using episode::Status;

TrackStep state(bool in_view, double bearing, double distance, int action, int teacher) {
  TrackStep s;
  s.in_view = in_view;
  s.bearing = bearing;
  s.distance = distance;
  s.action = action;
  s.teacher = teacher;
  return s;
}

TrackedEpisode episode_of(const char* world, std::uint32_t index, std::vector<TrackStep> steps, Status status,
                          Cause cause = Cause::kNone) {
  TrackedEpisode e;
  e.world = world;
  e.episode = index;
  e.half_fov = 0.5;
  e.steps = std::move(steps);
  e.status = status;
  e.cause = cause;
  return e;
}

// Out at the view's left edge, found again two steps later.
TrackedEpisode found_again() {
  return episode_of("w", 0,
                    {state(true, 0.1, 2, 0, 0),    // walks on
                     state(true, 0.4, 2, 0, 1),    // walks on where the teacher turns: the person leaves
                     state(false, 0.6, 2, 1, 1),   // turns after them, as the teacher does
                     state(false, 0.55, 2, 2, 1),  // turns back the other way, the teacher does not
                     state(true, 0.3, 2, 1, 1), state(true, 0.1, 2, -1, 1)},
                    Status::kSuccess);
}

// Beyond the lost distance, then alternating until the judge gives up.
TrackedEpisode lost_far() {
  std::vector<TrackStep> steps = {state(true, -0.3, 4.8, 2, 2)};
  for (int j = 1; j <= 10; ++j) steps.push_back(state(false, -0.2, 6.0, j == 10 ? -1 : j == 1 ? 0 : j % 2 ? 1 : 2, 0));
  return episode_of("w", 1, steps, Status::kFailure, Cause::kPersonLost);
}

// Out of view at the last state, a collision ending it.
TrackedEpisode ended_by_collision() {
  return episode_of("v", 0, {state(true, -0.05, 1.0, 1, 2), state(false, 0.7, 0.6, -1, 1)}, Status::kFailure,
                    Cause::kCollisionObstacle);
}

TEST(Exits, BucketsCountStepsSinceTheExit) {
  EXPECT_EQ(exit_bucket(0), 0);
  EXPECT_EQ(exit_bucket(1), 1);
  EXPECT_EQ(exit_bucket(2), 1);
  EXPECT_EQ(exit_bucket(3), 2);
  EXPECT_EQ(exit_bucket(5), 2);
  EXPECT_EQ(exit_bucket(6), 3);
  EXPECT_EQ(exit_bucket(40), 3);
}

TEST(Exits, AnExitFoundAgainCountsTheStepThatLetThePersonOutAndTheStepsOutOfView) {
  const ExitSummary s = summarise_exits({found_again()});
  EXPECT_EQ(s.episodes, 1);
  EXPECT_EQ(s.lost_episodes, 0);
  const ExitGroup& g = s.found;
  EXPECT_EQ(g.exits, 1);
  EXPECT_EQ(g.at_edge, 1);
  EXPECT_EQ(g.before_forward, 1);
  EXPECT_EQ(g.before_teacher, 0);
  EXPECT_EQ(g.first_toward, 1);
  EXPECT_EQ(g.steps[0], 1);
  EXPECT_EQ(g.agreed[0], 1);
  EXPECT_EQ(g.steps[1], 1);
  EXPECT_EQ(g.agreed[1], 0);
  EXPECT_EQ(g.run_steps(), 2);
  EXPECT_EQ(g.toward, 1);
  EXPECT_EQ(g.turn_pairs, 1);
  EXPECT_EQ(g.reversals, 1);
  EXPECT_EQ(s.lost.exits + s.ended.exits, 0);
}

TEST(Exits, ALostPersonsExitCountsEveryActionOutOfViewUntilTheEnd) {
  const ExitSummary s = summarise_exits({lost_far()});
  EXPECT_EQ(s.lost_episodes, 1);
  const ExitGroup& g = s.lost;
  EXPECT_EQ(g.exits, 1);
  EXPECT_EQ(g.at_edge, 0) << "farther than the lost distance, within the field of view";
  EXPECT_EQ(g.before_toward, 1);
  EXPECT_EQ(g.before_teacher, 1);
  EXPECT_EQ(g.first_forward, 1);
  // Actions from states 1-9 (state 10 is the last): 1, 2, 3 and 3 steps after the exit.
  EXPECT_EQ(g.steps[0], 1);
  EXPECT_EQ(g.steps[1], 2);
  EXPECT_EQ(g.steps[2], 3);
  EXPECT_EQ(g.steps[3], 3);
  EXPECT_EQ(g.agreed[0], 1);
  EXPECT_EQ(g.agreed[1] + g.agreed[2] + g.agreed[3], 0);
  EXPECT_EQ(g.toward, 4) << "the right turns at states 2, 4, 6 and 8, the person on the right";
  EXPECT_EQ(g.turn_pairs, 7);
  EXPECT_EQ(g.reversals, 7);
}

TEST(Exits, AnExitAtTheLastStateOfAnotherFailureHasNoActionOutOfView) {
  const ExitSummary s = summarise_exits({found_again(), lost_far(), ended_by_collision()});
  EXPECT_EQ(s.episodes, 3);
  EXPECT_EQ(s.ended.exits, 1);
  EXPECT_EQ(s.ended.at_edge, 1);
  EXPECT_EQ(s.ended.before_away, 1) << "a left turn with the person a little to the right";
  EXPECT_EQ(s.ended.first_forward + s.ended.first_toward + s.ended.first_away, 0);
  EXPECT_EQ(s.ended.run_steps(), 0);
  EXPECT_EQ(s.found.exits, 1);
  EXPECT_EQ(s.lost.exits, 1);
}

TEST(Exits, TheReportHasARowAGroupAndTheCsvALineAState) {
  const std::vector<TrackedEpisode> all = {found_again(), lost_far(), ended_by_collision()};
  const std::string md = exits_markdown(summarise_exits(all));
  EXPECT_NE(md.find("3 episodes, 1 of them ended with the person lost"), std::string::npos) << md;
  EXPECT_NE(md.find("| found again | 1 | 1.00 | 1.00 / 0.00 / 0.00 | 0.00 | 0.00 / 1.00 / 0.00 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| lost (the episode failed) | 1 | 0.00 |"), std::string::npos) << md;
  const std::string csv = exits_csv(all);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 6 + 11 + 2);
  EXPECT_EQ(csv.rfind("world,episode,step,in_view", 0), 0u);
  EXPECT_NE(csv.find("\nw,1,10,0,6.000,-0.2000,-1,0,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace follow::orchestrator
