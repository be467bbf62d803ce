#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "follow_scenario/pool.hpp"
#include "follow_scenario/scenario.hpp"

namespace follow::scenario {
namespace {
namespace fs = std::filesystem;

std::string workspace(const std::string& name) { return std::string(FOLLOW_SCENARIOS_DIR) + "/" + name + ".yaml"; }

class Pool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("follow_pool_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(Pool, SwitchesByNameAndLoadsEachWorldOnce) {
  write_pool_file((dir_ / "pool.txt").string(), {workspace("test_eight"), workspace("test_trapezoid")}, "two tests");
  ScenarioPool pool(load_scenario(workspace("test_base_square")), (dir_ / "pool.txt").string());
  EXPECT_EQ(pool.size(), 3u);
  EXPECT_EQ(pool.front().name, "test_base_square");
  EXPECT_TRUE(pool.contains("test_eight"));
  EXPECT_FALSE(pool.contains("test_irregular_room"));
  const Scenario& eight = pool.get("test_eight");
  EXPECT_EQ(eight.name, "test_eight");
  EXPECT_EQ(&pool.get("test_eight"), &eight);  // loaded once, and its address kept
  EXPECT_EQ(&pool.get("test_base_square"), &pool.front());
  EXPECT_NE(eight.script.duration(), pool.get("test_trapezoid").script.duration());
  EXPECT_EQ(read_pool_file((dir_ / "pool.txt").string()).size(), 2u);
}

// The learner's teacher reads a pool with no scenario of its own: the first listed is front.
TEST_F(Pool, APoolFileAloneStartsWithItsFirstScenario) {
  write_pool_file((dir_ / "pool.txt").string(), {workspace("test_trapezoid"), workspace("test_eight")}, "two");
  ScenarioPool pool((dir_ / "pool.txt").string());
  EXPECT_EQ(pool.size(), 2u);
  EXPECT_EQ(pool.front().name, "test_trapezoid");
  EXPECT_EQ(&pool.get("test_trapezoid"), &pool.front());
}

TEST_F(Pool, RelativePathsCommentsAndTheNodesOwnScenarioListed) {
  fs::copy_file(workspace("test_eight"), dir_ / "eight.yaml");
  // Only its name is read until an episode asks for it (its world lies elsewhere).
  const std::string text = "# a pool\n\n  eight.yaml  # relative to the pool\n" + workspace("test_base_square") + "\n";
  const std::string pool_file = write("pool.txt", text);
  ScenarioPool pool(load_scenario(workspace("test_base_square")), pool_file);
  EXPECT_EQ(pool.size(), 2u);
  EXPECT_TRUE(pool.contains("eight"));  // no name of its own: its file's stem, as load_scenario reads it
}

TEST_F(Pool, BadPoolsAreOneLineNamingFileAndLine) {
  auto expect = [&](const std::string& pool_file, std::initializer_list<const char*> parts) {
    try {
      ScenarioPool pool(load_scenario(workspace("test_base_square")), pool_file);
      ADD_FAILURE() << pool_file << " was taken";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      for (const char* p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
    }
  };
  expect((dir_ / "none.txt").string(), {"none.txt", "cannot read"});
  expect(write("missing.txt", "# x\nnot_there.yaml\n"), {"missing.txt:2", "not_there.yaml", "no such scenario file"});
  write("list.yaml", "- not\n- a scenario\n");
  expect(write("list.txt", "list.yaml\n"), {"list.txt:1", "list.yaml", "not a scenario"});
  write("bad.yaml", "name: [unclosed\n");
  expect(write("bad.txt", "bad.yaml\n"), {"bad.txt:1", "bad.yaml"});
  write("same_name.yaml", "name: test_base_square\nworld: elsewhere.world\n");
  expect(write("twice.txt", "same_name.yaml\n"), {"twice.txt:1", "test_base_square", "is also"});

  try {
    ScenarioPool empty(write("empty.txt", "# nothing\n"));
    ADD_FAILURE() << "an empty pool was taken";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("lists no scenario"), std::string::npos) << e.what();
  }

  ScenarioPool pool(load_scenario(workspace("test_base_square")));
  try {
    pool.get("test_eight");
    ADD_FAILURE() << "a scenario outside the pool was given";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("'test_eight' is not among the 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace follow::scenario
