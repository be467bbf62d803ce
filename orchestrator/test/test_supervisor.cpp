// The sequencer and the supervisor on a fake clock: no process, no DDS.
#include <gtest/gtest.h>

#include "orchestrator/supervisor.hpp"

namespace follow::orchestrator {
namespace {

using namespace std::chrono_literals;
using Kind = EnvCommand::Kind;

constexpr Time kT0 = Time{} + std::chrono::hours(1);

// Two environments, each with its sim_bridge (0, 1) and the policy both share (2).
class SupervisorTest : public ::testing::Test {
 protected:
  SupervisorTest() : sup_({"sim_bridge", "sim_bridge", "policy"}, {{0, 2}, {1, 2}}, options(), kT0) {}

  static SupervisorOptions options() {
    SupervisorOptions o;
    o.heartbeat_timeout = 10s;
    o.stall_timeout = 5s;
    return o;
  }
  // Every node of every environment reports `env`'s episode handled and `step` steps.
  void all_report(Time now, std::uint32_t step = 0) {
    for (int k = 0; k < 2; ++k)
      for (int n : {k, 2}) sup_.heard(k, n, true, true, sup_.sequencer(k).key(), step, now);
  }
  void all_report_alive(Time now) {
    for (int k = 0; k < 2; ++k)
      for (const auto& v : sup_.views(k)) sup_.heard(k, v.node, true, v.reset_done, v.key, v.step, now);
  }
  const std::vector<std::string> alive_{"", "", ""};
  Supervisor sup_;
};

TEST(Sequencer, ResetIsSaidAgainEverySecondUntilEveryNodeHandledItThenStartOnce) {
  Sequencer s;
  std::vector<NodeView> views(2);
  s.begin(7, kT0);
  EXPECT_EQ(s.advance(kT0, views).kind, Kind::kReset);
  EXPECT_EQ(s.advance(kT0 + 500ms, views).kind, Kind::kNone);
  EXPECT_EQ(s.advance(kT0 + 1s, views).kind, Kind::kReset);
  views[0].reset_done = views[1].reset_done = true;
  views[0].key = views[1].key = {7, 0};
  views[1].key = {6, 0};  // still the last episode's
  EXPECT_EQ(s.advance(kT0 + 2s, views).kind, Kind::kReset);
  views[1].key = {7, 0};
  const EnvCommand start = s.advance(kT0 + 2100ms, views);
  EXPECT_EQ(start.kind, Kind::kStart);
  EXPECT_EQ(start.key, (episode::EpisodeKey{7, 0}));
  EXPECT_EQ(s.phase(), Phase::kRunning);
  EXPECT_EQ(s.advance(kT0 + 3s, views).kind, Kind::kNone);
  EXPECT_FALSE(s.finish({6, 0}));  // an older episode's metrics
  EXPECT_TRUE(s.finish({7, 0}));
  EXPECT_EQ(s.phase(), Phase::kIdle);
}

TEST(Sequencer, AnAbandonedAttemptsMetricsAreIgnored) {
  Sequencer s;
  std::vector<NodeView> views(1);
  s.begin(3, kT0);
  views[0].reset_done = true;
  views[0].key = {3, 0};
  EXPECT_EQ(s.advance(kT0, views).kind, Kind::kStart);
  s.retry(kT0 + 1s);
  EXPECT_EQ(s.key(), (episode::EpisodeKey{3, 1}));
  EXPECT_EQ(s.advance(kT0 + 1s, views).kind, Kind::kReset);  // attempt 0 handled is not attempt 1
  EXPECT_FALSE(s.finish({3, 0}));
}

TEST_F(SupervisorTest, AKilledNodeRestartsAndOnlyTheEpisodesItWasPartOfRunAgain) {
  sup_.sequencer(0).begin(0, kT0);
  sup_.sequencer(1).begin(1, kT0);
  all_report(kT0);
  sup_.advance(0, kT0);
  sup_.advance(1, kT0);
  const Decision d = sup_.check(kT0 + 1s, {"killed by signal 9", "", ""});
  ASSERT_EQ(d.restart, std::vector<int>{0});
  EXPECT_FALSE(d.kill);  // it is dead already
  EXPECT_EQ(d.why, "killed by signal 9");
  ASSERT_EQ(d.retries.size(), 1u);
  EXPECT_EQ(d.retries[0].env, 0);
  EXPECT_EQ(d.retries[0].key, (episode::EpisodeKey{0, 0}));
  EXPECT_EQ(d.retries[0].node, "sim_bridge");
  EXPECT_EQ(sup_.sequencer(0).key(), (episode::EpisodeKey{0, 1}));
  EXPECT_EQ(sup_.sequencer(0).phase(), Phase::kResetting);
  EXPECT_EQ(sup_.sequencer(1).key(), (episode::EpisodeKey{1, 0})) << "env1 did not hear that node";
  EXPECT_TRUE(d.fail.empty());
  sup_.spawned(d.restart, kT0 + 2s);
  EXPECT_FALSE(sup_.all_heard());
  EXPECT_EQ(sup_.restarts(0), 1);
}

TEST_F(SupervisorTest, TheSharedPolicyDyingAbandonsEveryRunningEpisode) {
  sup_.sequencer(0).begin(0, kT0);
  sup_.sequencer(1).begin(1, kT0);
  const Decision d = sup_.check(kT0, {"", "", "exited with status 1"});
  EXPECT_EQ(d.retries.size(), 2u);
}

TEST_F(SupervisorTest, ANodeDyingBetweenEpisodesRestartsWithNothingToRunAgain) {
  const Decision d = sup_.check(kT0, {"", "exited with status 1", ""});
  EXPECT_EQ(d.restart, std::vector<int>{1});
  EXPECT_TRUE(d.retries.empty());
}

TEST_F(SupervisorTest, ASilentNodeIsKilledAfterTheHeartbeatTimeoutNotBefore) {
  all_report(kT0);
  EXPECT_TRUE(sup_.check(kT0 + 9s, alive_).empty());
  for (int k = 0; k < 2; ++k) sup_.heard(k, 2, true, false, {}, 0, kT0 + 9s);  // the policy alone speaks
  const Decision d = sup_.check(kT0 + 10500ms, alive_);
  ASSERT_EQ(d.restart, std::vector<int>{0});
  EXPECT_TRUE(d.kill);
  EXPECT_EQ(d.why, "no heartbeat for 10 s");
}

TEST_F(SupervisorTest, AStalledEpisodeRunsAgainAndTheThirdStallRestartsItsNodes) {
  sup_.sequencer(0).begin(0, kT0);
  all_report(kT0);
  ASSERT_EQ(sup_.advance(0, kT0).kind, Kind::kStart);
  Time now = kT0;
  for (int stall = 1; stall <= 2; ++stall) {
    all_report(now, 4);  // steps, then nothing
    now += 1s;
    EXPECT_TRUE(sup_.check(now, alive_).empty()) << "progress";
    now += 4s;
    all_report_alive(now);
    EXPECT_TRUE(sup_.check(now, alive_).empty()) << "4 s without a step: not yet";
    now += 1s + 1ms;
    const Decision d = sup_.check(now, alive_);
    ASSERT_EQ(d.retries.size(), 1u) << "stall " << stall;
    EXPECT_TRUE(d.restart.empty());
    EXPECT_EQ(d.retries[0].reason.rfind("stalled, no step for 5 s (steps: sim_bridge 4 policy 4)", 0), 0u)
        << d.retries[0].reason;
    EXPECT_EQ(sup_.sequencer(0).key().attempt, static_cast<std::uint32_t>(stall));
    all_report(now);
    ASSERT_EQ(sup_.advance(0, now).kind, Kind::kStart);
  }
  all_report(now, 4);
  now += 1s;
  sup_.check(now, alive_);
  now += 5s + 1ms;
  all_report_alive(now);
  const Decision d = sup_.check(now, alive_);
  EXPECT_EQ(d.restart, (std::vector<int>{0, 2}));
  EXPECT_TRUE(d.kill);
  EXPECT_NE(d.why.find("stalled 3 times in one episode"), std::string::npos) << d.why;
  ASSERT_EQ(d.retries.size(), 1u);
  EXPECT_EQ(sup_.sequencer(0).stalls(), 0);
}

TEST_F(SupervisorTest, ANodeThatHeartbeatsButNeverHandlesTheResetIsRestartedAfterTwiceTheStallTimeout) {
  sup_.sequencer(0).begin(4, kT0);
  Time now = kT0;
  for (; now < kT0 + 10s; now += 1s) {
    sup_.heard(0, 0, true, true, {4, 0}, 0, now);
    sup_.heard(0, 2, true, true, {3, 0}, 0, now);  // the policy still reports the last episode
    sup_.heard(1, 1, true, false, {}, 0, now);
    sup_.heard(1, 2, true, true, {3, 0}, 0, now);
    sup_.advance(0, now);
    EXPECT_TRUE(sup_.check(now, alive_).empty());
  }
  now += 1s;
  sup_.heard(0, 2, true, true, {3, 0}, 0, now);
  sup_.heard(0, 0, true, true, {4, 0}, 0, now);
  const Decision d = sup_.check(now, alive_);
  ASSERT_EQ(d.restart, std::vector<int>{2});
  EXPECT_TRUE(d.kill);
  EXPECT_EQ(d.why, "did not handle the RESET within 10 s (it reports episode 3 attempt 0)");
}

TEST_F(SupervisorTest, ANodePausedPastTheLeaseIsLeftToTheHeartbeatTimeoutAndThenCatchesUp) {
  // The policy is frozen (SIGSTOP) while environment 0 resets: silent, so the RESET rule
  // leaves it alone; it resumes before the heartbeat timeout and handles the RESET.
  sup_.sequencer(0).begin(0, kT0);
  for (Time now = kT0; now <= kT0 + 9s; now += 1s) {
    sup_.heard(0, 0, true, true, {0, 0}, 0, now);
    sup_.heard(1, 1, true, false, {}, 0, now);
    EXPECT_EQ(sup_.advance(0, now).kind, Kind::kReset) << "said every second";
    EXPECT_TRUE(sup_.check(now, alive_).empty());
  }
  const Time back = kT0 + 9500ms;
  for (int k = 0; k < 2; ++k) sup_.heard(k, 2, true, true, {0, 0}, 0, back);
  EXPECT_TRUE(sup_.check(back, alive_).empty());
  EXPECT_EQ(sup_.advance(0, back).kind, Kind::kStart);
}

TEST_F(SupervisorTest, ANodeRestartedTooOftenFailsTheRun) {
  for (int i = 1; i <= 5; ++i) {
    const Decision d = sup_.check(kT0, {"", "", "exited with status 1"});
    EXPECT_TRUE(d.fail.empty()) << "restart " << i;
    sup_.spawned(d.restart, kT0);
  }
  const Decision d = sup_.check(kT0, {"", "", "exited with status 1"});
  EXPECT_EQ(d.fail, "policy failed more than 5 times");
}

TEST_F(SupervisorTest, AfterTheGraphIsMendedNoEnvironmentCountsThePauseAsAStall) {
  sup_.sequencer(0).begin(0, kT0);
  all_report(kT0);
  ASSERT_EQ(sup_.advance(0, kT0).kind, Kind::kStart);
  sup_.check(kT0 + 1s, alive_);
  // Mending another node's restart took 30 s: the clocks start again.
  sup_.mended(kT0 + 31s);
  all_report_alive(kT0 + 34s);
  EXPECT_TRUE(sup_.check(kT0 + 34s, alive_).empty());
}

}  // namespace
}  // namespace follow::orchestrator
