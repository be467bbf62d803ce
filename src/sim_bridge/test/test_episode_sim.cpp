// One environment in process: the test-time variations of the base's speed and of the
// action duration, drawn per episode.
#include <gtest/gtest.h>

#include <cmath>

#include "follow_scenario/scenario.hpp"
#include "follow_episode/actions.hpp"
#include "sim_bridge/episode_sim.hpp"

namespace follow::sim {
namespace {

scenario::Scenario workspace(const std::string& name) {
  return scenario::load_scenario(std::string(FOLLOW_SCENARIOS_WORLDS) + "/../" + name + ".yaml");
}
scenario::Scenario base_test() { return workspace("test_base_square"); }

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

// A simulator switched to another scenario (a pool's next world) plays exactly what one
// made for that scenario plays: the same start, frames, contacts and motion; and back.
TEST(EpisodeSim, SwitchedToAnotherScenarioPlaysItAsOneMadeForIt) {
  const auto robot = load_robot_model(FOLLOW_DEFAULT_URDF);
  const auto render = render_options(robot.camera);
  const scenario::Scenario base = base_test(), room = workspace("test_irregular_room");
  EpisodeSim switched(base, robot, render), fresh_room(room, robot, render), fresh_base(base, robot, render);
  auto same = [&](EpisodeSim& a, EpisodeSim& b, std::uint32_t episode) {
    a.reset(5, episode);
    b.reset(5, episode);
    std::vector<std::uint8_t> fa, fb;
    for (int k = 0; k < 12; ++k) {
      a.render(fa);
      b.render(fb);
      ASSERT_EQ(fa, fb) << "frame " << k;
      EXPECT_EQ(a.state().robot.x, b.state().robot.x);
      EXPECT_EQ(a.state().robot.yaw, b.state().robot.yaw);
      EXPECT_EQ(a.state().contacts.size(), b.state().contacts.size());
      a.step(episode::kPaperActions[k % 3].linear, episode::kPaperActions[k % 3].angular);
      b.step(episode::kPaperActions[k % 3].linear, episode::kPaperActions[k % 3].angular);
    }
  };
  switched.reset(5, 0);
  switched.set_scenario(room);
  EXPECT_EQ(switched.scenario().name, "test_irregular_room");
  same(switched, fresh_room, 2);
  std::vector<std::uint8_t> in_room, in_base;
  switched.render(in_room);
  switched.set_scenario(base);
  same(switched, fresh_base, 2);
  switched.reset(5, 2);
  fresh_room.reset(5, 2);
  switched.render(in_base);
  fresh_room.render(in_room);
  EXPECT_NE(in_base, in_room) << "the two worlds look alike: the test shows nothing";
}

}  // namespace
}  // namespace follow::sim
