#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "expect_error.hpp"

#include "follow_scenario/scenario.hpp"
#include "follow_scenario/shapes.hpp"

namespace follow::scenario {
namespace {
namespace fs = std::filesystem;

void expect_error(const std::string& file, std::initializer_list<const char*> parts) {
  follow::scenario::expect_error(file, parts, [](const std::string& f) { load_scenario(f); });
}

TEST(Scenario, EveryWorkspaceScenarioLoadsAndValidates) {
  const auto files = list_scenario_files(FOLLOW_SCENARIOS_DIR);
  ASSERT_EQ(files.size(), 14u);
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const Scenario s = load_scenario(f);
    EXPECT_FALSE(s.name.empty());
    EXPECT_FALSE(s.description.empty());
    EXPECT_TRUE(s.world.has_floor());
    EXPECT_GT(s.script.duration(), 10.0);
    ASSERT_FALSE(s.scripts.empty());
    EXPECT_EQ(s.scripts.front().duration(), s.script.duration());
    EXPECT_DOUBLE_EQ(s.person_speed, 0.55);
    EXPECT_DOUBLE_EQ(s.control_period, 0.5);
    EXPECT_EQ(s.termination.max_steps, 150);
  }
}

TEST(Scenario, PaperEpisodeCountsAndNamesResolve) {
  EXPECT_EQ(load_scenario(resolve_scenario("test_base_square")).episodes, 50);
  EXPECT_EQ(load_scenario(resolve_scenario("test_irregular_room")).episodes, 100);
  EXPECT_THROW(resolve_scenario("no_such_scenario"), ScenarioError);
}

TEST(Scenario, ATrajectoryListGivesOneScriptEach) {
  const Scenario one = load_scenario(resolve_scenario("test_trapezoid"));
  EXPECT_EQ(one.scripts.size(), 1u);
  const Scenario s = load_scenario(resolve_scenario("train_curriculum"));
  ASSERT_EQ(s.scripts.size(), 7u);
  const Scenario paper = load_scenario(resolve_scenario("train_base_square"));
  EXPECT_NEAR(s.scripts[0].duration(), paper.script.duration(), 1e-9);  // the paper's loop first
  EXPECT_NEAR(s.scripts[1].duration(), s.scripts[0].duration(), 1e-6);  // the same square, clockwise
  EXPECT_GT(s.scripts[2].duration(), s.scripts[0].duration());  // the larger square
}

TEST(Scenario, ShapesDeriveTimesFromTheWalkingSpeed) {
  const Scenario s = load_scenario(resolve_scenario("test_base_square"));
  const auto& wps = s.script.trajectories.at(0).waypoints;
  double length = 0;
  for (std::size_t i = 1; i < wps.size(); ++i)
    length += (wps[i].X_WA.translation() - wps[i - 1].X_WA.translation()).norm();
  // Times come from the arc length of the rounded path; the chords between waypoints
  // are a hair shorter on the curves.
  EXPECT_NEAR(s.script.duration(), length / 0.55, 0.005 * s.script.duration());
  // 16 m of square less what the four rounded corners cut (about 0.15 m each).
  EXPECT_GT(length, 15.3);
  EXPECT_LT(length, 16.0);
}

TEST(Scenario, MalformedInputFailsWithFilePlaceAndReason) {
  expect_error("missing_world.yaml", {"missing_world.yaml:1:", "world", "does_not_exist.world"});
  expect_error("negative_speed.yaml", {"negative_speed.yaml:3:", "person.speed", "outside"});
  expect_error("unknown_key.yaml", {"unknown_key.yaml:3:", "randomise", "unknown key"});
  expect_error("bad_yaml.yaml", {"bad_yaml.yaml:", "not valid YAML"});
  expect_error("bad_colour.yaml", {"bad_colour.yaml:2:", "person.shirt", "1.400000 is outside [0, 1]"});
  expect_error("both_trajectory_keys.yaml", {"both_trajectory_keys.yaml:", "trajectories", "not both"});
  expect_error("bad_waypoints.yaml", {"bad_waypoints.yaml:7:", "trajectory.waypoints[2].time", "does not increase"});
}

TEST(Scenario, LookAlikesNameTheTestsTheyWereShapedAfter) {
  int lookalikes = 0;
  for (const auto& f : list_scenario_files(FOLLOW_SCENARIOS_DIR)) {
    const Scenario s = load_scenario(f);
    if (s.name.rfind("test_", 0) == 0 || s.name == "train_base_square") {
      EXPECT_TRUE(s.derived_from.empty()) << s.name;
      continue;
    }
    EXPECT_FALSE(s.derived_from.empty()) << s.name << " is ours and shaped after the tests";
    EXPECT_NE(s.description.find("LOOK-ALIKE"), std::string::npos) << s.name;
    ++lookalikes;
  }
  EXPECT_EQ(lookalikes, 8);
}

TEST(Scenario, PersonLooksAndTestTimeVariationsLoad) {
  const fs::path dir = fs::temp_directory_path() / ("follow_scenario_keys_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "s.yaml") << "world: " << FOLLOW_SCENARIOS_DIR << "/worlds/training_room.world\n"
                                << "person: {height: 1.55, shirt: [0.1, 0.2, 0.3], trousers: [0.4, 0.5, 0.6]}\n"
                                << "randomize: {robot_speed_scale: [0.8, 1.2], control_period: [0.4, 0.6]}\n"
                                << "derived_from: [test_eight]\ntags: {room: l, obstacles: 3}\n";
  const Scenario s = load_scenario((dir / "s.yaml").string());
  EXPECT_DOUBLE_EQ(s.person_height, 1.55);
  ASSERT_TRUE(s.shirt && s.trousers);
  EXPECT_DOUBLE_EQ(s.shirt->g, 0.2);
  EXPECT_DOUBLE_EQ(s.trousers->b, 0.6);
  EXPECT_DOUBLE_EQ(s.randomize.robot_speed_scale.hi, 1.2);
  ASSERT_TRUE(s.randomize.control_period);
  EXPECT_DOUBLE_EQ(s.randomize.control_period->lo, 0.4);
  EXPECT_EQ(s.derived_from, std::vector<std::string>{"test_eight"});
  EXPECT_EQ(s.tag("room"), "l");
  EXPECT_EQ(s.tag("obstacles"), "3");
  EXPECT_EQ(s.tag("none"), "");

  // A variant: fresh seed and the variations, its world found from anywhere.
  ScenarioVariant v;
  v.name = "test_eight-varied";
  v.seed = 123456;
  v.robot_speed_scale = Range{0.7, 0.9};
  v.note = "for the test";
  fs::create_directories(dir / "elsewhere");
  std::ofstream(dir / "elsewhere" / "v.yaml") << scenario_variant_yaml(resolve_scenario("test_eight"), v);
  const Scenario varied = load_scenario((dir / "elsewhere" / "v.yaml").string());
  const Scenario original = load_scenario(resolve_scenario("test_eight"));
  EXPECT_EQ(varied.name, "test_eight-varied");
  EXPECT_EQ(varied.seed, 123456u);
  EXPECT_DOUBLE_EQ(varied.randomize.robot_speed_scale.lo, 0.7);
  EXPECT_EQ(varied.episodes, original.episodes);
  EXPECT_EQ(varied.script.trajectories.front().waypoints.size(), original.script.trajectories.front().waypoints.size());
  EXPECT_NE(varied.description.find("Variant: for the test"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Shapes, PolygonAndEight) {
  PathOptions o;
  const Trajectory sq = polygon_trajectory({{-2, -2}, {2, -2}, {2, 2}, {-2, 2}}, o);
  EXPECT_GT(sq.waypoints.size(), 50u);
  for (const auto& w : sq.waypoints) EXPECT_LE(w.X_WA.translation().cwiseAbs().maxCoeff(), 2.0 + 1e-9);
  const Trajectory eight = eight_trajectory({0, 0}, 3.0, 0.0, o);
  EXPECT_NEAR(eight.waypoints.front().X_WA.translation().norm(), 0.0, 1e-9);
  // A lemniscate of Bernoulli with tips at +-a is 2 * 2.62206 a (the lemniscate constant) around.
  double length = 0;
  for (std::size_t i = 1; i < eight.waypoints.size(); ++i)
    length += (eight.waypoints[i].X_WA.translation() - eight.waypoints[i - 1].X_WA.translation()).norm();
  EXPECT_NEAR(length, 5.24412 * 3.0, 0.05);
  o.speed = -1;
  EXPECT_THROW(polygon_trajectory({{0, 0}, {1, 0}}, o), std::invalid_argument);
}

TEST(Scenario, RobotStartsOnThePathFacingThePerson) {
  Eigen::Isometry3d behind = Eigen::Isometry3d::Identity();
  behind.translation() = Eigen::Vector3d(0, 0, 0);
  Eigen::Isometry3d person = Eigen::Isometry3d::Identity();
  person.translation() = Eigen::Vector3d(0, 2, 0);
  const Eigen::Isometry3d X_WR = robot_start_pose(behind, person, RobotStart{});
  EXPECT_NEAR(X_WR.translation().norm(), 0.0, 1e-12);
  const Eigen::Vector3d fwd = X_WR.linear().col(0);
  EXPECT_NEAR(std::atan2(fwd.y(), fwd.x()), M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace follow::scenario
