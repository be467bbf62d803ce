// The shipped policy file, pinned: the held-out suite on a fixed small subset (the first
// 10 worlds of rooms-v1's test split, 4 episodes each; the paper's five tests with fresh
// seeds and with the robot's speed and action duration varied, 4 episodes each), through
// the whole graph. Evaluation is deterministic, so on this machine the counts repeat
// exactly; the bounds leave a few episodes for another CPU's floating point. A broken or
// replaced policy file that follows worse fails here.
#include "../episode/orchestrator_fixture.hpp"

#include "reward_monitor/episode_csv.hpp"

namespace {

using namespace follow::testing;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Measured with the shipped file (IMF-B16, seed 2: 420,000 steps of imitation, each frame
// standardised, Adam at 1e-3 decayed over the second half, the update's forward pass in
// bfloat16) on this subset, the same counts as the first 4 episodes of each run of its full
// suite (docs/results.md), and the bound each count may reach: three episodes more. (The
// files shipped before it: IMF-420 11 and 1, IM-FN3 11 and 1 as well; L3N-FT 18 and 4, L2-FT
// 20 and 5, IM-A2C after 300,000 steps of imitation 26 and 6, P-IM 30 and 9.)
constexpr int kWorldEpisodes = 40, kWorldFailuresMeasured = 11, kWorldFailuresBound = 14;
constexpr int kTestEpisodes = 40, kTestFailuresMeasured = 3, kTestFailuresBound = 6;

class ShippedPolicy : public Orchestrator {};

TEST_F(ShippedPolicy, FollowsWithinItsBoundsOnAFixedSubsetOfTheHeldOutSuite) {
  auto run = start({"eval", "generalization", "--worlds", "10", "--episodes", "4", "--envs", "2", "--out", dir_.string()});
  const auto st = run.wait_for(900s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish");
  int worlds = 0, world_failures = 0, tests = 0, test_failures = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    if (!fs::exists(e.path() / "episodes.csv")) continue;
    const bool world = e.path().filename().string().rfind("rooms-v1-", 0) == 0;
    for (const auto& ep : follow::reward::read_episode_csv((e.path() / "episodes.csv").string()).episodes) {
      (world ? worlds : tests) += 1;
      (world ? world_failures : test_failures) += ep.failed ? 1 : 0;
    }
  }
  ASSERT_EQ(worlds, kWorldEpisodes);
  ASSERT_EQ(tests, kTestEpisodes);
  const std::string report = slurp(dir_ / "report.md");
  EXPECT_LE(world_failures, kWorldFailuresBound) << "held-out worlds: " << world_failures << " of " << worlds
                                                 << " failed (measured " << kWorldFailuresMeasured << ")\n" << report;
  EXPECT_LE(test_failures, kTestFailuresBound) << "the five tests: " << test_failures << " of " << tests
                                               << " failed (measured " << kTestFailuresMeasured << ")\n" << report;
  std::printf("shipped policy: %d of %d held-out episodes failed (bound %d), %d of %d test episodes (bound %d)\n",
              world_failures, worlds, kWorldFailuresBound, test_failures, tests, kTestFailuresBound);
}

}  // namespace
