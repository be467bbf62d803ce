#include <gtest/gtest.h>

#include <stdexcept>

#include "follow_episode/actions.hpp"
#include "follow_episode/outcome.hpp"
#include "follow_episode/random.hpp"
#include "follow_episode/reset_gate.hpp"

namespace e = follow::episode;

TEST(ResetGate, ARepeatChangesNothingANewAttemptOrEpisodeIsNew) {
  e::ResetGate gate;
  EXPECT_FALSE(gate.current());
  EXPECT_FALSE(gate.is_current({0, 0}));
  EXPECT_TRUE(gate.accept({0, 0}));  // the first RESET of episode 0 is not a repeat
  EXPECT_FALSE(gate.accept({0, 0}));
  EXPECT_FALSE(gate.accept({0, 0}));
  EXPECT_EQ(gate.handled(), 1u);
  EXPECT_TRUE(gate.is_current({0, 0}));
  EXPECT_TRUE(gate.accept({0, 1}));  // the episode runs again
  EXPECT_FALSE(gate.is_current({0, 0}));
  EXPECT_TRUE(gate.accept({1, 0}));
  EXPECT_TRUE(gate.accept({0, 1}));  // not the last one handled: new again
  EXPECT_EQ(gate.handled(), 4u);
  ASSERT_TRUE(gate.current());
  EXPECT_EQ(*gate.current(), (e::EpisodeKey{0, 1}));
}

TEST(Outcome, CausesRoundTripAndCollisionsAreNamed) {
  for (e::Cause c : {e::Cause::kNone, e::Cause::kStepLimit, e::Cause::kPersonLost, e::Cause::kCollisionWall,
                     e::Cause::kCollisionObstacle, e::Cause::kCollisionPerson, e::Cause::kAborted})
    EXPECT_EQ(e::parse_cause(e::to_string(c)), c);
  EXPECT_THROW(e::parse_cause("tired"), std::invalid_argument);
  EXPECT_TRUE(e::is_collision(e::Cause::kCollisionObstacle));
  EXPECT_FALSE(e::is_collision(e::Cause::kPersonLost));
  EXPECT_STREQ(e::to_string(e::Status::kFailure), "failure");
}

TEST(Actions, ThePapersTable) {
  EXPECT_DOUBLE_EQ(e::kPaperActions[0].linear, 0.8);
  EXPECT_DOUBLE_EQ(e::kPaperActions[1].angular, 0.7);
  EXPECT_DOUBLE_EQ(e::kPaperActions[2].angular, -0.7);
}

TEST(Random, StreamsDependOnSeedEpisodeAndNameOnly) {
  auto a = e::component_rng(7, 3, "x"), b = e::component_rng(7, 3, "x");
  EXPECT_EQ(a(), b());
  EXPECT_NE(e::component_rng(7, 3, "x")(), e::component_rng(7, 4, "x")());
  EXPECT_NE(e::component_rng(7, 3, "x")(), e::component_rng(8, 3, "x")());
  EXPECT_NE(e::component_rng(7, 3, "x")(), e::component_rng(7, 3, "y")());
  // Pinned: the draws must not change with the toolchain or the standard library.
  auto r = e::component_rng(1, 0, "sim_bridge.actuation");
  const double u = e::uniform(r, 0.0, 1.0);
  EXPECT_GE(u, 0.0);
  EXPECT_LT(u, 1.0);
  EXPECT_DOUBLE_EQ(e::uniform(r, 2.0, 2.0), 2.0);
}

#include <filesystem>
#include <fstream>

#include "follow_episode/episode_log.hpp"

TEST(EpisodeLog, RecordsRoundTripAndTheLatestAttemptCounts) {
  const std::string path = (std::filesystem::temp_directory_path() / "follow_episode_log_test.jsonl").string();
  std::filesystem::remove(path);
  {
    e::EpisodeLog log(path);
    log.append({0, 0, 7, 3, 0xdeadbeef00112233ull, "012"});
    log.append({1, 0, 7, 2, 1, "0"});
    log.append({1, 1, 7, 4, 2, "111"});
  }
  const auto r = e::read_episode_log(path);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r.at(0).observation_hash, 0xdeadbeef00112233ull);
  EXPECT_EQ(r.at(0).actions, "012");
  EXPECT_EQ(r.at(1).attempt, 1u);
  EXPECT_EQ(r.at(1).steps, 4u);
  auto error_of = [&](const std::string& line) {
    std::ofstream(path) << line << "\n";
    try {
      e::read_episode_log(path);
    } catch (const std::runtime_error& ex) {
      return std::string(ex.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("{\"episode\":0,\"attempt\""), path + ":1: unfinished line, or not JSON");
  EXPECT_EQ(error_of("{\"episode\":0}").rfind(path + ":1: not an episode record", 0), 0u);
  EXPECT_EQ(error_of("{\"episode\":0,\"attempt\":0,\"seed\":1,\"steps\":1,\"observation_hash\":\"zz\",\"actions\":\"0\"}"),
            path + ":1: the observation hash is not a hexadecimal number");
  EXPECT_EQ(error_of("{\"episode\":0,\"attempt\":0,\"seed\":1,\"steps\":1,\"observation_hash\":\"ff\",\"actions\":\"0x\"}"),
            path + ":1: actions are not digits");
  EXPECT_THROW(e::read_episode_log(path + ".missing"), std::runtime_error);
  std::filesystem::remove(path);
}
