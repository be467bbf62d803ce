// One environment in process: the test-time variations of the base's speed and of the
// action duration, drawn per episode.
#include <gtest/gtest.h>

#include <cmath>

#include "follow_scenario/scenario.hpp"
#include "follow_episode/actions.hpp"
#include "sim_bridge/episode_sim.hpp"

namespace follow::sim {
namespace {

scenario::Scenario base_test() {
  return scenario::load_scenario(std::string(FOLLOW_SCENARIOS_WORLDS) + "/../test_base_square.yaml");
}

double walked(EpisodeSim& env, int steps) {
  const BasePose start = env.state().robot;
  for (int k = 0; k < steps; ++k) env.step(episode::kPaperActions[0].linear, 0.0);
  return std::hypot(env.state().robot.x - start.x, env.state().robot.y - start.y);
}

TEST(Actuation, WithoutVariationsIsTheScenarios) {
  const scenario::Scenario s = base_test();
  const auto [scale, period] = draw_actuation(s, 7, 3);
  EXPECT_EQ(scale, 1.0);
  EXPECT_EQ(period, s.control_period);
}

TEST(Actuation, IsDrawnPerEpisodeInRangeAndTheSameForTheSameSeed) {
  scenario::Scenario s = base_test();
  s.randomize.robot_speed_scale = {0.8, 1.2};
  s.randomize.control_period = scenario::Range{0.4, 0.6};
  bool differs = false;
  for (std::uint32_t e = 0; e < 20; ++e) {
    const auto a = draw_actuation(s, 11, e), b = draw_actuation(s, 11, e);
    EXPECT_EQ(a, b);
    EXPECT_GE(a.first, 0.8);
    EXPECT_LE(a.first, 1.2);
    EXPECT_GE(a.second, 0.4);
    EXPECT_LE(a.second, 0.6);
    differs = differs || a != draw_actuation(s, 11, 0);
  }
  EXPECT_TRUE(differs);
}

TEST(Actuation, TheBaseAchievesTheScaledSpeedForTheEpisodesActionDuration) {
  const auto robot = load_robot_model(FOLLOW_DEFAULT_URDF);
  scenario::Scenario plain = base_test(), slow = base_test();
  plain.randomize = {};
  slow.randomize = {};
  slow.randomize.robot_speed_scale = {0.5, 0.5};
  slow.randomize.control_period = scenario::Range{0.25, 0.25};
  EpisodeSim a(plain, robot), b(slow, robot);
  a.reset(1, 0);
  b.reset(1, 0);
  EXPECT_DOUBLE_EQ(b.control_period(), 0.25);
  EXPECT_DOUBLE_EQ(b.robot_speed_scale(), 0.5);
  const double full = walked(a, 2), scaled = walked(b, 2);
  EXPECT_NEAR(a.state().time, 1.0, 1e-9);
  EXPECT_NEAR(b.state().time, 0.5, 1e-9);
  // Half the speed for half the time: a quarter of the way.
  EXPECT_NEAR(scaled, full / 4, 0.05 * full);
}

TEST(EpisodeSim, WithoutACameraRefusesToRender) {
  const scenario::Scenario s = base_test();
  EpisodeSim env(s, load_robot_model(FOLLOW_DEFAULT_URDF));
  env.reset(1, 0);
  std::vector<std::uint8_t> rgb;
  EXPECT_THROW(env.render(rgb), std::logic_error);
}

}  // namespace
}  // namespace follow::sim
