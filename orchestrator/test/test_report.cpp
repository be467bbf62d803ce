#include <gtest/gtest.h>

#include "orchestrator/report.hpp"

namespace follow::orchestrator {
namespace {

TEST(Wilson, HandComputedIntervals) {
  // 14 failures in 50 (the paper's 0.28): centre (0.28 + 1.92/50)/(1 + 3.84/50) ...
  const Interval i = wilson_interval(14, 50);
  EXPECT_NEAR(i.low, 0.1748, 1e-3);
  EXPECT_NEAR(i.high, 0.4171, 1e-3);
  const Interval none = wilson_interval(0, 50);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.0713, 1e-3);
  const Interval empty = wilson_interval(0, 0);
  EXPECT_DOUBLE_EQ(empty.high, 1.0);
}

TEST(Summary, CountsCausesAndMeans) {
  std::vector<reward::EpisodeMetrics> eps(4);
  eps[0].accumulated_reward = 100;
  eps[0].length = 150;
  eps[1].accumulated_reward = 50;
  eps[1].length = 20;
  eps[1].failed = true;
  eps[1].cause = reward::Cause::kPersonLost;
  eps[2].accumulated_reward = 10;
  eps[2].length = 10;
  eps[2].failed = true;
  eps[2].cause = reward::Cause::kCollisionWall;
  eps[3].accumulated_reward = 0;
  eps[3].length = 20;
  const RunSummary s = summarise("test_eight", "oracle", eps, 1);
  EXPECT_EQ(s.failures, 2);
  EXPECT_DOUBLE_EQ(s.failure_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.mean_accumulated_reward, 40.0);
  EXPECT_DOUBLE_EQ(s.mean_length, 50.0);
  EXPECT_EQ(s.causes.at("person_lost"), 1);
  EXPECT_EQ(s.causes.at("collision_wall"), 1);
  const std::string md = to_markdown(s, "");
  EXPECT_NE(md.find("| test_eight | 4 | 0.50 |"), std::string::npos) << md;
  EXPECT_NE(to_json(s).find("\"failure_causes\":{\"collision_wall\":1,\"person_lost\":1}"), std::string::npos);
}

RunSummary run(const std::string& name, const std::string& policy, int episodes, int failures, double reward) {
  RunSummary s;
  s.scenario = name;
  s.policy = policy;
  s.episodes = episodes;
  s.failures = failures;
  s.failure_rate = static_cast<double>(failures) / episodes;
  s.failure_rate_95 = wilson_interval(failures, episodes);
  s.mean_accumulated_reward = reward;
  if (failures > 0) s.causes["person_lost"] = failures;
  return s;
}

TEST(Generalization, PoolsEpisodesAndWeightsMeansByThem) {
  const RunSummary p = pooled({run("a", "x", 4, 1, 100.0), run("b", "x", 12, 3, 20.0)}, "both");
  EXPECT_EQ(p.scenario, "both");
  EXPECT_EQ(p.episodes, 16);
  EXPECT_EQ(p.failures, 4);
  EXPECT_DOUBLE_EQ(p.failure_rate, 0.25);
  EXPECT_DOUBLE_EQ(p.mean_accumulated_reward, (4 * 100.0 + 12 * 20.0) / 16);
  EXPECT_EQ(p.causes.at("person_lost"), 4);
  EXPECT_EQ(pooled({}, "none").episodes, 0);
}

TEST(Generalization, BreaksWorldsDownByLabelAndSetsPoliciesSideBySide) {
  auto suite = [](const std::string& policy, int l_failures) {
    std::vector<LabelledRun> s;
    s.push_back({run("w1", policy, 4, l_failures, 10), "worlds", "", {{"family", "rooms-v1"}, {"split", "test"}, {"room", "l"}, {"path", "loop"}}});
    s.push_back({run("w2", policy, 4, 0, 10), "worlds", "", {{"family", "rooms-v1"}, {"split", "test"}, {"room", "u"}, {"path", "loop"}}});
    s.push_back({run("test_eight-fresh", policy, 50, 5, 10), "fresh", "test_eight", {}});
    s.push_back({run("test_eight-varied", policy, 50, 10, 10), "varied", "test_eight", {}});
    return s;
  };
  const std::string md = generalization_markdown({suite("mine", 3), suite("oracle", 0)}, "note");
  for (const char* part : {"# Generalization: mine, oracle", "## Held-out worlds: 2 worlds of rooms-v1 test split",
                           "| all held-out worlds | 8 | 0.38 (", "| l | 4 | 0.75 (", "| u | 4 | 0.00 (",
                           "| loop | 8 | 0.38 (", "| mine | w1 (l, loop) 3/4: person_lost 3 |", "| oracle | none failed |",
                           "| test_eight | 50 | 0.51 | 0.10 (", "| test_eight | 50 | 0.51 | 0.20 (", "| all five | 50 | - |"})
    EXPECT_NE(md.find(part), std::string::npos) << part << "\n" << md;
  const auto mine = suite("mine", 3);
  const auto worst = worst_worlds(mine, 5);
  ASSERT_EQ(worst.size(), 1u);
  EXPECT_EQ(worst.front()->summary.scenario, "w1");
}

TEST(Generalization, CountsTurnsReversedAndTheLostEpisodesThatEndAlternating) {
  TurnReversals t;
  count_turns(t, "0012", false);  // one reversal: right after left
  EXPECT_EQ(t.steps, 4);
  EXPECT_EQ(t.reversals, 1);
  EXPECT_EQ(t.lost, 0);
  // Lost, its last 8 actions 0 1 2 1 2 1 2 0: 5 of their 7 neighbours reverse the turn.
  count_turns(t, "0000000001212120", true);
  EXPECT_EQ(t.steps, 4 + 16);
  EXPECT_EQ(t.reversals, 1 + 5);
  EXPECT_EQ(t.lost, 1);
  EXPECT_EQ(t.lost_alternating, 1);
  // Lost turning one way: not alternating; the alternation before its last 8 does not count.
  count_turns(t, "1212121211111111", true);
  EXPECT_EQ(t.reversals, 1 + 5 + 8);
  EXPECT_EQ(t.lost, 2);
  EXPECT_EQ(t.lost_alternating, 1);
  // Four reversals in the last 8 are not enough; a short episode counts what it has.
  count_turns(t, "00012121", true);
  count_turns(t, "212121", true);
  EXPECT_EQ(t.steps, 50);
  EXPECT_EQ(t.reversals, 23);
  EXPECT_EQ(t.lost, 4);
  EXPECT_EQ(t.lost_alternating, 2);
  RunSummary a = run("a", "x", 4, 1, 0), b = run("b", "x", 4, 1, 0);
  a.turns = t;
  b.turns = {10, 2, 1, 1};
  const TurnReversals p = pooled({a, b}, "both").turns;
  EXPECT_EQ(p.steps, t.steps + 10);
  EXPECT_EQ(p.reversals, t.reversals + 2);
  EXPECT_EQ(p.lost_alternating, 3);
  std::vector<LabelledRun> suite{{a, "worlds", "", {{"family", "rooms-v1"}, {"split", "validation"}}},
                                 {b, "worlds", "", {{"family", "rooms-v1"}, {"split", "validation"}}}};
  const std::string md = generalization_markdown({suite}, "note");
  EXPECT_NE(md.find("x 0.42 of steps, lost 3 of 5 times alternating"), std::string::npos) << md;
  // Runs that kept no action log say nothing of turns.
  suite[0].summary.turns = suite[1].summary.turns = {};
  EXPECT_EQ(generalization_markdown({suite}, "note").find("Turns reversed"), std::string::npos);
}

}  // namespace
}  // namespace follow::orchestrator
