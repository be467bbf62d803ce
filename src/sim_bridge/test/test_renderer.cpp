// What the camera sees, not golden bytes: where the person's shirt lands in the image.
#include <gtest/gtest.h>

#include <cmath>

#include "follow_scenario/world.hpp"
#include "sim_bridge/renderer.hpp"

namespace follow::sim {
namespace {

struct Blob {
  int pixels = 0;
  double centre_x = 0, centre_y = 0;
};

// Pixels of the red shirt: red well above green and blue.
Blob shirt(const std::vector<std::uint8_t>& rgb, int w, int h) {
  Blob b;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = &rgb[3 * (static_cast<std::size_t>(y) * w + x)];
      if (p[0] > 80 && p[1] * 2 < p[0] && p[2] * 2 < p[0]) {
        ++b.pixels;
        b.centre_x += x;
        b.centre_y += y;
      }
    }
  if (b.pixels > 0) {
    b.centre_x /= b.pixels;
    b.centre_y /= b.pixels;
  }
  return b;
}

class Render : public ::testing::Test {
 protected:
  Render() : robot_(load_robot_model(FOLLOW_DEFAULT_URDF)) {}

  Blob look(const scenario::World& world, double person_x, double person_y, int w = 128, int h = 128) {
    auto renderer = make_osmesa_renderer(world, render_options(robot_.camera, w, h));
    FrameState s;
    s.X_WC = robot_.camera.X_BC;  // the robot at the origin, facing +x
    s.X_WH.translation() = Eigen::Vector3d(person_x, person_y, 0);
    s.X_WH.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // facing the robot
    s.appearance = default_appearance(world);
    s.appearance.shirt = {1, 0, 0, 1};
    renderer->render(s, rgb_);
    EXPECT_EQ(rgb_.size(), static_cast<std::size_t>(w) * h * 3);
    return shirt(rgb_, w, h);
  }

  RobotModel robot_;
  std::vector<std::uint8_t> rgb_;
};

TEST_F(Render, PersonTwoMetresAheadAppearsCentred) {
  const auto world = scenario::load_world(FOLLOW_SCENARIOS_WORLDS "/training_room.world");
  const Blob b = look(world, 2.0, 0.0);
  ASSERT_GT(b.pixels, 100);
  EXPECT_NEAR(b.centre_x, 63.5, 3.0);
}

TEST_F(Render, TwentyDegreesLeftAppearsLeftOfCentre) {
  const auto world = scenario::load_world(FOLLOW_SCENARIOS_WORLDS "/training_room.world");
  const double a = 20.0 * M_PI / 180.0;
  const Blob b = look(world, 2.0 * std::cos(a), 2.0 * std::sin(a));
  ASSERT_GT(b.pixels, 50);
  // A pinhole puts 20 degrees at f * tan(20 deg) left of centre, f = 64 / tan(29 deg).
  const double expected = 63.5 - 64.0 / std::tan(29.0 * M_PI / 180.0) * std::tan(a);
  EXPECT_LT(b.centre_x, 50.0);
  EXPECT_NEAR(b.centre_x, expected, 8.0);  // the camera sits 0.225 m ahead of the base centre
}

TEST_F(Render, PersonBehindTheRobotOrBehindAnObstacleIsNotSeen) {
  const auto room = scenario::load_world(FOLLOW_SCENARIOS_WORLDS "/training_room.world");
  EXPECT_EQ(look(room, -2.0, 0.0).pixels, 0);
  const auto hidden = scenario::load_world(FOLLOW_TEST_DATA "/obstacle_room.world");
  EXPECT_EQ(look(hidden, 2.5, 0.0).pixels, 0);
  EXPECT_GT(look(hidden, 2.5, 1.2).pixels, 30);  // stepped out from behind the screen
}

TEST_F(Render, SizeAndEncodingFollowTheRequest) {
  const auto world = scenario::load_world(FOLLOW_SCENARIOS_WORLDS "/training_room.world");
  const Blob wide = look(world, 2.0, 0.0, 640, 480);
  EXPECT_NEAR(wide.centre_x, 319.5, 10.0);
  EXPECT_EQ(rgb_.size(), 640u * 480u * 3u);
  look(world, 2.0, 0.0, 64, 48);
  EXPECT_EQ(rgb_.size(), 64u * 48u * 3u);
  EXPECT_THROW(make_osmesa_renderer(world, render_options(robot_.camera, 1280, 720)), std::invalid_argument);
}

TEST_F(Render, LegsSwingWithTheWalkPhase) {
  const auto world = scenario::load_world(FOLLOW_SCENARIOS_WORLDS "/training_room.world");
  auto renderer = make_osmesa_renderer(world, render_options(robot_.camera));
  FrameState s;
  s.X_WC = robot_.camera.X_BC;
  s.X_WH.translation() = Eigen::Vector3d(2.0, 0, 0);
  s.X_WH.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // side on
  s.appearance = default_appearance(world);
  std::vector<std::uint8_t> a, b, c;
  s.walk_phase = 0.0;
  renderer->render(s, a);
  s.walk_phase = 0.25;
  renderer->render(s, b);
  s.walk_phase = 1.0;
  renderer->render(s, c);
  EXPECT_NE(a, b);  // mid-stride differs from legs together
  EXPECT_EQ(a, c);  // one full cycle later: the same figure
}

TEST(Appearance, SeededPerEpisodeWithinTheScenarioRanges) {
  const auto world = scenario::load_world(FOLLOW_SCENARIOS_WORLDS "/training_room.world");
  scenario::Randomization r;
  r.light_intensity = {0.6, 1.3};
  r.light_direction_jitter = 0.4;
  r.wall_colour_jitter = 0.15;
  r.clothing_colours = true;
  const Appearance a = draw_appearance(world, r, 9, 2), b = draw_appearance(world, r, 9, 2),
                   c = draw_appearance(world, r, 9, 3);
  EXPECT_EQ(a.light_scale, b.light_scale);
  EXPECT_EQ(a.shirt.r, b.shirt.r);
  EXPECT_NE(a.light_scale, c.light_scale);
  EXPECT_GE(a.light_scale, 0.6);
  EXPECT_LE(a.light_scale, 1.3);
  EXPECT_NEAR(a.light_direction.norm(), 1.0, 1e-12);
  EXPECT_LE(std::abs(a.wall_tint.r - 1.0), 0.15);
  const Appearance plain = draw_appearance(world, follow::scenario::Randomization{}, 9, 2);  // nothing randomised
  EXPECT_EQ(plain.light_scale, 1.0);
  EXPECT_EQ(plain.wall_tint.g, 1.0);
}

TEST(Appearance, ObstacleColoursAreDrawnPerEpisodeAfterEverythingElse) {
  const auto world = scenario::load_world(FOLLOW_SCENARIOS_WORLDS "/training_room_obstacles.world");
  scenario::Randomization r;
  r.light_intensity = {0.6, 1.3};
  r.clothing_colours = true;
  const Appearance without = draw_appearance(world, r, 9, 2);
  EXPECT_TRUE(without.solid_colours.empty());
  r.obstacle_colours = true;
  const Appearance a = draw_appearance(world, r, 9, 2), b = draw_appearance(world, r, 9, 3);
  // The other draws are those of the scenario without obstacle colours.
  EXPECT_EQ(a.light_scale, without.light_scale);
  EXPECT_EQ(a.shirt.r, without.shirt.r);
  EXPECT_EQ(a.trousers.b, without.trousers.b);
  ASSERT_EQ(a.solid_colours.size(), world.solids.size());
  int obstacles = 0;
  for (std::size_t i = 0; i < world.solids.size(); ++i) {
    const auto& s = world.solids[i];
    if (s.role != scenario::SolidRole::kObstacle) {
      EXPECT_EQ(a.solid_colours[i].r, s.colour.r) << s.name;  // walls and floor as the world has them
      continue;
    }
    ++obstacles;
    EXPECT_NE(a.solid_colours[i].r, s.colour.r) << s.name;
    EXPECT_NE(a.solid_colours[i].g, b.solid_colours[i].g) << s.name << ": the same in two episodes";
    EXPECT_GE(a.solid_colours[i].b, 0.05);
    EXPECT_LE(a.solid_colours[i].b, 0.95);
  }
  EXPECT_EQ(obstacles, 4);
}

}  // namespace
}  // namespace follow::sim
