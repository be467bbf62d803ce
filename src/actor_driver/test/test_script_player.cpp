#include <gtest/gtest.h>

#include <cmath>

#include "actor_driver/script_player.hpp"
#include "follow_scenario/shapes.hpp"

namespace follow::actor {
namespace {

using scenario::ActorScript;
using scenario::Trajectory;
using scenario::Waypoint;

Waypoint wp(double t, double x, double y, double yaw) {
  Waypoint w;
  w.time = t;
  w.X_WA.translation() = Eigen::Vector3d(x, y, 0);
  w.X_WA.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return w;
}

double yaw(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d f = X.linear().col(0);
  return std::atan2(f.y(), f.x());
}

ActorScript corridor(double tension, bool loop = true) {
  ActorScript s;
  s.loop = loop;
  Trajectory t;
  t.tension = tension;
  t.waypoints = {wp(0, 0, 0, 0), wp(4, 2, 0, 0), wp(5, 2, 0, M_PI / 2), wp(9, 2, 2, M_PI / 2)};
  s.trajectories.push_back(t);
  return s;
}

ActorScript square(double speed = 0.55) {
  scenario::PathOptions o;
  o.speed = speed;
  ActorScript s;
  s.trajectories.push_back(scenario::polygon_trajectory({{-2, -2}, {2, -2}, {2, 2}, {-2, 2}}, o));
  return s;
}

TEST(ScriptPlayer, PassesThroughEveryWaypointAtItsTime) {
  for (double tension : {0.0, 0.5, 1.0}) {
    const ScriptPlayer p(corridor(tension, false), 1.3);
    for (const auto& w : corridor(tension).trajectories[0].waypoints) {
      const PersonState st = p.at(w.time);
      EXPECT_NEAR((st.X_WH.translation() - w.X_WA.translation()).norm(), 0.0, 1e-12) << "t " << w.time;
      EXPECT_NEAR(yaw(st.X_WH), yaw(w.X_WA), 1e-9);
    }
  }
}

TEST(ScriptPlayer, InterpolatesSmoothlyBetweenWaypoints) {
  const ScriptPlayer straight(corridor(1.0), 1.3);
  // Tension 1: a straight segment, eased symmetrically, so half time is half way.
  EXPECT_NEAR(straight.at(2.0).X_WH.translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(straight.at(2.0).X_WH.translation().y(), 0.0, 1e-12);
  EXPECT_LT(straight.at(1.0).X_WH.translation().x(), 0.5);  // eases out of the waypoint
  // The heading turns between the turning waypoints, half way at half time.
  EXPECT_NEAR(yaw(straight.at(4.5).X_WH), M_PI / 4, 1e-9);
  // Position is continuous: no jumps between nearby times.
  const ScriptPlayer curved(corridor(0.0), 1.3);
  for (double t = 0.0; t + 0.01 < 9.0; t += 0.01)  // (an open path jumps back when it loops)
    EXPECT_LT((curved.at(t + 0.01).X_WH.translation() - curved.at(t).X_WH.translation()).norm(), 0.05) << t;
}

TEST(ScriptPlayer, HeadingFollowsThePathOfAShape) {
  const ScriptPlayer p(square(), 1.3);
  // Mid-way along the first side (south, walked towards +x), the person faces +x.
  const double t_mid = 2.0 / 0.55;
  const PersonState st = p.at(t_mid);
  EXPECT_NEAR(st.X_WH.translation().y(), -2.0, 1e-6);
  EXPECT_NEAR(yaw(st.X_WH), 0.0, 1e-3);
  EXPECT_NEAR(st.speed, 0.55, 0.01);
  // A quarter loop later it walks the east side, facing +y.
  EXPECT_NEAR(yaw(p.at(t_mid + p.duration() / 4).X_WH), M_PI / 2, 1e-3);
}

TEST(ScriptPlayer, LoopsAndHolds) {
  const ScriptPlayer loop(corridor(0.0, true), 1.3);
  const PersonState a = loop.at(1.7), b = loop.at(1.7 + 2 * loop.duration());
  EXPECT_NEAR((a.X_WH.translation() - b.X_WH.translation()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(b.distance - a.distance, 2 * loop.length(), 1e-9);
  EXPECT_TRUE(b.walking);
  const ScriptPlayer once(corridor(0.0, false), 1.3);
  const PersonState end = once.at(100.0);
  EXPECT_NEAR((end.X_WH.translation() - Eigen::Vector3d(2, 2, 0)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(end.walking);
  EXPECT_DOUBLE_EQ(end.speed, 0.0);
}

TEST(ScriptPlayer, WalkPhaseAdvancesWithDistance) {
  const ScriptPlayer p(square(), 1.3);
  for (double t : {0.0, 1.0, 7.3, 20.0, 61.0}) {
    const PersonState st = p.at(t);
    EXPECT_NEAR(st.walk_phase, std::fmod(st.distance / 1.3, 1.0), 1e-12);
    EXPECT_GE(st.walk_phase, 0.0);
    EXPECT_LT(st.walk_phase, 1.0);
  }
  EXPECT_NEAR(p.at(10.0).distance, 10.0 * 0.55, 0.02);  // even pace on the rounded square
}

TEST(ScriptPlayer, SameTimeSamePoseBitForBit) {
  const ScriptPlayer a(square(), 1.3), b(square(), 1.3);
  for (double t : {0.0, 3.3, 17.77, 250.1}) {
    const PersonState x = a.at(t), y = a.at(t), z = b.at(t);
    EXPECT_EQ(x.X_WH.matrix(), y.X_WH.matrix());
    EXPECT_EQ(x.X_WH.matrix(), z.X_WH.matrix());
    EXPECT_EQ(x.walk_phase, z.walk_phase);
  }
}

TEST(ActorEpisode, DelayStartHoldsThenWalks) {
  ActorScript s = corridor(1.0);
  s.delay_start = 2.0;
  const ScriptPlayer p(s, 1.3);
  ActorEpisode e(p);
  e.reset(10.0, {});
  EXPECT_FALSE(e.state_at(11.0).walking);
  EXPECT_NEAR(e.state_at(11.5).X_WH.translation().x(), 0.0, 1e-12);
  EXPECT_TRUE(e.state_at(12.5).walking);
  EXPECT_NEAR(e.state_at(14.0).X_WH.translation().x(), p.at(2.0).X_WH.translation().x(), 1e-12);
}

TEST(ActorEpisode, AutoStartFalseWaitsForTheStartCommand) {
  ActorScript s = corridor(1.0);
  s.auto_start = false;
  const ScriptPlayer p(s, 1.3);
  ActorEpisode e(p);
  e.reset(0.0, {});
  EXPECT_FALSE(e.state_at(30.0).walking);
  EXPECT_NEAR(e.state_at(30.0).X_WH.translation().norm(), 0.0, 1e-12);
  e.start(5.0);
  EXPECT_NEAR(e.state_at(7.0).X_WH.translation().x(), p.at(2.0).X_WH.translation().x(), 1e-12);
  e.start(6.0);  // a second start changes nothing
  EXPECT_NEAR(e.state_at(7.0).X_WH.translation().x(), p.at(2.0).X_WH.translation().x(), 1e-12);
}

TEST(ActorEpisode, SpeedScaleAndStartPhase) {
  const ScriptPlayer p(square(), 1.3);
  ActorEpisode fast(p);
  fast.reset(0.0, {2.0, 0.0});
  EXPECT_NEAR((fast.state_at(3.0).X_WH.translation() - p.at(6.0).X_WH.translation()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(fast.state_at(3.0).speed, 2 * p.at(6.0).speed, 1e-9);
  ActorEpisode shifted(p);
  shifted.reset(0.0, {1.0, 0.25});
  EXPECT_NEAR((shifted.state_at(1.0).X_WH.translation() - p.at(0.25 * p.duration() + 1.0).X_WH.translation()).norm(),
              0.0, 1e-12);
}

TEST(ActorEpisode, VariationIsSeededPerEpisode) {
  scenario::Randomization r;
  r.person_speed_scale = {0.8, 1.2};
  r.start_phase = {0.0, 1.0};
  const EpisodeVariation a = draw_variation(r, 7, 3), b = draw_variation(r, 7, 3), c = draw_variation(r, 7, 4);
  EXPECT_EQ(a.speed_scale, b.speed_scale);
  EXPECT_EQ(a.start_phase, b.start_phase);
  EXPECT_NE(a.start_phase, c.start_phase);
  EXPECT_GE(a.speed_scale, 0.8);
  EXPECT_LE(a.speed_scale, 1.2);
  const EpisodeVariation fixed = draw_variation({}, 7, 3);
  EXPECT_EQ(fixed.speed_scale, 1.0);
  EXPECT_EQ(fixed.start_phase, 0.0);
  EXPECT_EQ(fixed.script, 0u);
}

TEST(ActorEpisode, EachEpisodeDrawsOneOfTheScriptsAndTheOtherDrawsStay) {
  scenario::Randomization r;
  r.person_speed_scale = {0.8, 1.2};
  r.start_phase = {0.0, 1.0};
  std::vector<int> count(3, 0);
  for (std::uint32_t e = 0; e < 300; ++e) {
    const EpisodeVariation v = draw_variation(r, 7, e, 3), again = draw_variation(r, 7, e, 3);
    const EpisodeVariation one = draw_variation(r, 7, e);
    ASSERT_LT(v.script, 3u);
    EXPECT_EQ(v.script, again.script);
    EXPECT_EQ(v.speed_scale, one.speed_scale);  // a single-script scenario draws as before
    EXPECT_EQ(v.start_phase, one.start_phase);
    ++count[v.script];
  }
  for (int c : count) EXPECT_GT(c, 70);  // about 100 each
  // An episode plays the drawn script; the robot starts behind the person on it.
  const ScriptPlayer a(square(), 1.3), b(corridor(0.0), 1.3);
  ActorEpisode e(a);
  e.reset(b, 0.0, {});
  EXPECT_EQ(&e.player(), &b);
  EXPECT_NEAR((e.state_at(0.0).X_WH.translation() - b.at(0.0).X_WH.translation()).norm(), 0.0, 1e-12);
}

TEST(ActorEpisode, RobotStartsTwoMetresBackAlongThePath) {
  const ScriptPlayer p(square(), 1.3);
  ActorEpisode e(p);
  e.reset(0.0, {1.0, 0.5});  // half way round: on the north side, walking towards -x
  const Eigen::Isometry3d X_WR = robot_start(p, e, {}, 0.0);
  const PersonState person = e.state_at(0.0);
  const PersonState back = p.at(0.5 * p.duration() - 2.0 / 0.55);
  EXPECT_NEAR((X_WR.translation() - back.X_WH.translation()).norm(), 0.0, 0.01);
  const Eigen::Vector3d to_person = person.X_WH.translation() - X_WR.translation();
  EXPECT_NEAR(yaw(X_WR), std::atan2(to_person.y(), to_person.x()), 1e-9);
  // Starting at the loop's beginning, "back along the path" wraps to the loop's end.
  ActorEpisode first(p);
  first.reset(0.0, {});
  const Eigen::Isometry3d X_WR0 = robot_start(p, first, {}, 0.0);
  EXPECT_NEAR((X_WR0.translation() - p.at(p.duration() - 2.0 / 0.55).X_WH.translation()).norm(), 0.0, 0.01);
}

}  // namespace
}  // namespace follow::actor

namespace follow::actor {
namespace {

TEST(ScriptPlayer, PlaysAGazeboStyleActorWorld) {
  const auto world = scenario::load_world(GAZEBO_STYLE_WORLD);
  const scenario::Actor& a = world.actor();
  const ScriptPlayer p(a.script, 1.3);
  EXPECT_DOUBLE_EQ(p.duration(), 7.5);
  EXPECT_NEAR(p.at(2.0).X_WH.translation().y(), -2.0, 1e-12);  // its second waypoint
  EXPECT_NEAR(p.at(7.5 + 2.0).X_WH.translation().y(), -2.0, 1e-12);  // it loops
  EXPECT_GT(p.at(1.0).distance, 0.5);
  EXPECT_TRUE(p.at(1.0).walking);
}

}  // namespace
}  // namespace follow::actor
