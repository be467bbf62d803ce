#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "expect_error.hpp"

#include "follow_scenario/procedural.hpp"
#include "follow_scenario/scenario.hpp"

namespace follow::scenario {
namespace {
namespace fs = std::filesystem;

Family rooms() { return load_family(std::string(FOLLOW_SCENARIOS_DIR) + "/families/rooms-v1.yaml"); }

void expect_family_error(const std::string& file, std::initializer_list<const char*> parts) {
  follow::scenario::expect_error(file, parts, [](const std::string& f) { load_family(f); });
}

// A draw that fits its room (a few draws of a seed may not: the generator draws again).
GeneratedScenario first_fitting(const Family& f, const std::string& split, std::uint64_t seed) {
  for (int draw = 0; draw < 10; ++draw) {
    try {
      return generate_scenario(f, split, seed, draw);
    } catch (const ScenarioError&) {
    }
  }
  throw ScenarioError("no draw fits");
}

TEST(Family, TheWorkspaceFamilyLoadsWithDisjointSplits) {
  const Family f = rooms();
  EXPECT_EQ(f.name, "rooms-v1");
  EXPECT_EQ(f.version, 1);
  ASSERT_EQ(f.splits.size(), 3u);
  EXPECT_EQ(find_split(f, "train").first, 0u);
  EXPECT_EQ(find_split(f, "validation").first, 10000u);
  EXPECT_EQ(find_split(f, "test").first, 20000u);
  EXPECT_EQ(split_of(f, 20500).name, "test");
  EXPECT_EQ(f.room_shapes.size(), 5u);
  EXPECT_EQ(f.path_kinds.size(), 5u);
}

TEST(Family, BadFilesFailWithOneLineNamingFileLineAndKey) {
  expect_family_error("family_unknown_key.yaml", {"family_unknown_key.yaml:5:", "room.colour", "unknown key"});
  expect_family_error("family_out_of_range.yaml", {"family_out_of_range.yaml:4:", "obstacles.count", "must lie in"});
  expect_family_error("family_overlapping_splits.yaml", {"family_overlapping_splits.yaml:2:", "splits.test", "overlaps split train"});
  expect_family_error("family_unknown_shape.yaml", {"family_unknown_shape.yaml:3:", "room.shapes", "'hexagon'"});
  expect_family_error("does_not_exist.yaml", {"does_not_exist.yaml", "does not exist"});
}

TEST(Family, AnUnknownSplitOrASeedOutsideItIsOneLine) {
  const Family f = rooms();
  try {
    find_split(f, "holdout");
    ADD_FAILURE() << "an unknown split was found";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("no split 'holdout' (its splits: train, validation, test)"), std::string::npos) << e.what();
  }
  try {
    generate_scenario(f, "train", 20000, 0);
    ADD_FAILURE() << "a test seed was generated as train";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("seed 20000 is outside its train split [0, 9999]"), std::string::npos) << e.what();
  }
  try {
    resolve_family("rooms-v9");
    ADD_FAILURE() << "an unknown family resolved";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown scenario family 'rooms-v9'"), std::string::npos) << e.what();
  }
}

TEST(Generate, TheSameFamilySplitAndSeedGiveByteIdenticalText) {
  const Family f = rooms();
  for (std::uint64_t seed : {0ull, 17ull, 10003ull, 20000ull}) {
    const std::string split = split_of(f, seed).name;
    const GeneratedScenario a = first_fitting(f, split, seed), b = first_fitting(f, split, seed);
    EXPECT_EQ(a.sdf, b.sdf) << seed;
    EXPECT_EQ(a.yaml, b.yaml) << seed;
    EXPECT_EQ(a.name, f.name + "-" + std::to_string(seed));
  }
  EXPECT_NE(first_fitting(f, "test", 20000).sdf, first_fitting(f, "test", 20001).sdf);
}

TEST(Generate, EveryDrawLoadsThroughLibsdformatAsAValidScenario) {
  const Family f = rooms();
  const fs::path dir = fs::temp_directory_path() / ("follow_procedural_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::set<std::string> rooms_seen, paths_seen;
  for (std::uint64_t seed = 20000; seed < 20030; ++seed) {
    SCOPED_TRACE(seed);
    const GeneratedScenario g = first_fitting(f, "test", seed);
    std::ofstream(dir / g.world_file) << g.sdf;
    std::ofstream(dir / g.yaml_file) << g.yaml;
    const Scenario s = load_scenario((dir / g.yaml_file).string());
    EXPECT_EQ(s.name, g.name);
    EXPECT_EQ(s.tag("split"), "test");
    EXPECT_EQ(s.episodes, 4);
    EXPECT_TRUE(s.world.has_floor());
    EXPECT_GT(s.script.duration(), 10.0);
    EXPECT_GE(s.person_height, 1.5);
    EXPECT_LE(s.person_height, 1.9);
    ASSERT_TRUE(s.shirt.has_value());
    int walls = 0, obstacles = 0;
    for (const auto& solid : s.world.solids) {
      walls += solid.role == SolidRole::kWall;
      obstacles += solid.role == SolidRole::kObstacle;
    }
    EXPECT_GE(walls, 4);
    EXPECT_LE(obstacles, 8);
    rooms_seen.insert(s.tag("room"));
    paths_seen.insert(s.tag("path"));
  }
  fs::remove_all(dir);
  EXPECT_GE(rooms_seen.size(), 4u) << "30 seeds should show most room shapes";
  EXPECT_GE(paths_seen.size(), 4u) << "30 seeds should show most path kinds";
}

}  // namespace
}  // namespace follow::scenario
