// Procedural scenarios made real: checked by the oracle, generated all or nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "follow_scenario/procedural.hpp"
#include "orchestrator/procedural.hpp"

namespace follow::orchestrator {
namespace {
namespace fs = std::filesystem;

scenario::Family rooms() {
  return scenario::load_family(std::string(FOLLOW_SCENARIOS_DIR) + "/families/rooms-v1.yaml");
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Procedural, AKeptScenarioPassesTheOracleCheckAndRecordsIt) {
  const auto robot = sim::load_robot_model(FOLLOW_DEFAULT_URDF);
  const scenario::Family f = rooms();
  const fs::path dir = temp_dir("follow_checked");
  fs::create_directories(dir);
  const CheckedScenario c = generate_checked(f, "test", 20000, robot, dir.string());
  EXPECT_GE(c.check.successes, 9);
  EXPECT_EQ(c.check.episodes, 10);
  EXPECT_GE(c.draws, 1);
  EXPECT_NE(c.check_json.find("\"policy\": \"oracle\""), std::string::npos) << c.check_json;
  EXPECT_TRUE(fs::exists(dir / c.generated.world_file));
  // The check is the same on every run: the same seed keeps the same draw.
  const CheckedScenario again = generate_checked(f, "test", 20000, robot, dir.string());
  EXPECT_EQ(again.draws, c.draws);
  EXPECT_EQ(again.check.successes, c.check.successes);
  EXPECT_EQ(again.generated.sdf, c.generated.sdf);
  fs::remove_all(dir);
}

TEST(Procedural, AnEpisodeDrivenByTheTeacherItTracksIsPlayedAgainStateForState) {
  const auto robot = sim::load_robot_model(FOLLOW_DEFAULT_URDF);
  const auto s = scenario::load_scenario(std::string(FOLLOW_SCENARIOS_DIR) + "/test_base_square.yaml");
  std::string actions;
  TrackedEpisode t = track_episode(s, robot, s.seed, 2, actions);
  ASSERT_EQ(t.steps.size(), 1u);
  EXPECT_TRUE(t.steps[0].in_view) << "the robot starts facing the person";
  EXPECT_EQ(t.steps[0].action, -1);
  EXPECT_NEAR(t.half_fov, 0.5 * robot.camera.horizontal_fov, 1e-12);
  // Each replay one action longer: the teacher's at the last state reached.
  while (t.status == episode::Status::kRunning && actions.size() < 200) {
    actions += static_cast<char>('0' + t.steps.back().teacher);
    t = track_episode(s, robot, s.seed, 2, actions);
  }
  ASSERT_NE(t.status, episode::Status::kRunning);
  ASSERT_EQ(t.length(), static_cast<int>(actions.size()));
  int in_view = 0;
  for (int k = 0; k <= t.length(); ++k) {
    const TrackStep& st = t.steps[static_cast<std::size_t>(k)];
    EXPECT_EQ(st.action, k < t.length() ? actions[static_cast<std::size_t>(k)] - '0' : -1) << "state " << k;
    EXPECT_NEAR(st.distance, std::hypot(st.person_x - st.robot_x, st.person_y - st.robot_y), 1e-9) << "state " << k;
    in_view += st.in_view ? 1 : 0;
  }
  EXPECT_GE(in_view, t.length() * 9 / 10) << "the teacher keeps the person in view";
  // A shorter log plays the same first states and stops where it runs out.
  const TrackedEpisode part = track_episode(s, robot, s.seed, 2, actions.substr(0, 12));
  ASSERT_EQ(part.length(), 12);
  EXPECT_EQ(part.status, episode::Status::kRunning);
  for (std::size_t k = 0; k < part.steps.size(); ++k) {
    EXPECT_DOUBLE_EQ(part.steps[k].robot_x, t.steps[k].robot_x) << "state " << k;
    EXPECT_DOUBLE_EQ(part.steps[k].person_y, t.steps[k].person_y) << "state " << k;
  }
  try {
    track_episode(s, robot, s.seed, 2, "01x");
    ADD_FAILURE() << "a log with a letter for an action was played";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("action 2 is 'x'"), std::string::npos) << e.what();
  }
}

TEST(Procedural, GenerateSplitWritesEveryFileAndIsByteIdenticalOnASecondRun) {
  const scenario::Family f = rooms();
  const fs::path a = temp_dir("follow_split_a"), b = temp_dir("follow_split_b");
  const auto files = generate_split(f, "validation", 10000, 3, a.string(), true);
  ASSERT_EQ(files.size(), 3u);
  generate_split(f, "validation", 10000, 3, b.string(), true);
  for (const auto& name : {"rooms-v1-10000", "rooms-v1-10001", "rooms-v1-10002"}) {
    for (const char* ext : {".world", ".yaml", ".check.json"}) {
      SCOPED_TRACE(std::string(name) + ext);
      ASSERT_TRUE(fs::exists(a / (std::string(name) + ext)));
      EXPECT_EQ(read(a / (std::string(name) + ext)), read(b / (std::string(name) + ext)));
    }
    EXPECT_TRUE(fs::exists(a / (std::string(name) + ".png")));
  }
  const std::string index = read(a / "index.csv");
  EXPECT_EQ(index.rfind("seed,scenario,draws,oracle_successes,oracle_episodes,room,", 0), 0u) << index;
  EXPECT_EQ(std::count(index.begin(), index.end(), '\n'), 4);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Procedural, ACachedSplitIsCopiedWhileItMatchesAndRemadeWhenItDoesNot) {
  const scenario::Family f = rooms();
  const fs::path root = temp_dir("follow_split_cache");
  const fs::path cache = root / "cache";
  bool hit = true;
  const auto made = generate_split_cached(f, "validation", 10000, 2, (root / "a").string(), cache.string(), true, false, &hit);
  ASSERT_EQ(made.size(), 2u);
  EXPECT_FALSE(hit) << "an empty cache";
  const fs::path entry = cache / "rooms-v1-validation-10000-2";
  ASSERT_TRUE(fs::exists(entry / "index.csv"));
  auto same_as_a = [&](const fs::path& dir) {
    for (const char* name : {"index.csv", "rooms-v1-10000.world", "rooms-v1-10001.yaml", "rooms-v1-10001.check.json"}) {
      SCOPED_TRACE(dir.string() + "/" + name);
      ASSERT_TRUE(fs::exists(dir / name));
      EXPECT_EQ(read(dir / name), read(root / "a" / name));
    }
  };
  const auto copied = generate_split_cached(f, "validation", 10000, 2, (root / "b").string(), cache.string(), true, false, &hit);
  EXPECT_TRUE(hit);
  ASSERT_EQ(copied.size(), 2u);
  EXPECT_EQ(fs::path(copied[1]).filename(), "rooms-v1-10001.yaml");
  EXPECT_TRUE(fs::exists(root / "b" / "rooms-v1-10000.png"));
  same_as_a(root / "b");
  // Another range, or a world that no longer matches its seed, is generated anew.
  generate_split_cached(f, "validation", 10000, 1, (root / "c").string(), cache.string(), true, false, &hit);
  EXPECT_FALSE(hit) << "one world is not the two cached";
  std::ofstream(entry / "rooms-v1-10000.world", std::ios::app) << "<!-- edited -->";
  generate_split_cached(f, "validation", 10000, 2, (root / "d").string(), cache.string(), true, false, &hit);
  EXPECT_FALSE(hit) << "an edited world was reused";
  same_as_a(root / "d");
  generate_split_cached(f, "validation", 10000, 2, (root / "e").string(), cache.string(), true, false, &hit);
  EXPECT_TRUE(hit) << "the stale entry was not replaced";
  // A cache that cannot be made costs the run nothing.
  std::ofstream(root / "a-file") << "not a folder";
  const auto uncached =
      generate_split_cached(f, "validation", 10000, 2, (root / "f").string(), (root / "a-file").string(), true, false, &hit);
  EXPECT_FALSE(hit);
  EXPECT_EQ(uncached.size(), 2u);
  same_as_a(root / "f");
  for (const auto& e : fs::directory_iterator(cache))
    EXPECT_EQ(e.path().filename().string().find(".new-"), std::string::npos) << "staging left behind: " << e.path();
  fs::remove_all(root);
}

TEST(Procedural, TheWorldCacheFollowsItsVariableAndCanBeTurnedOff) {
  const char* before = std::getenv("FOLLOW_WORLD_CACHE");
  const char* xdg_before = std::getenv("XDG_CACHE_HOME");
  const std::string kept = before ? before : "", xdg_kept = xdg_before ? xdg_before : "";
  ::setenv("FOLLOW_WORLD_CACHE", "off", 1);
  EXPECT_EQ(world_cache_dir(), "");
  ::setenv("FOLLOW_WORLD_CACHE", "/somewhere/worlds", 1);
  EXPECT_EQ(world_cache_dir(), "/somewhere/worlds");
  ::unsetenv("FOLLOW_WORLD_CACHE");
  ::setenv("XDG_CACHE_HOME", "/xdg", 1);
  EXPECT_EQ(world_cache_dir(), "/xdg/follow/worlds");
  if (before) ::setenv("FOLLOW_WORLD_CACHE", kept.c_str(), 1);
  if (xdg_before) ::setenv("XDG_CACHE_HOME", xdg_kept.c_str(), 1);
  else ::unsetenv("XDG_CACHE_HOME");
}

TEST(Procedural, ASeedOutsideTheSplitIsRefusedAndWritesNothing) {
  const fs::path out = temp_dir("follow_split_outside");
  try {
    generate_split(rooms(), "train", 9999, 2, out.string(), true);  // 9999 is train, 10000 validation
    ADD_FAILURE() << "seeds across two splits were generated";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("seeds 9999-10000 are not all in its train split [0, 9999]"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(Procedural, NoFeasibleDrawFailsWithOneLineAndLeavesTheFolderAsItWas) {
  // Rooms of 6 m with the path kept 2.9 m from every wall: no path fits any draw.
  const fs::path dir = temp_dir("follow_infeasible");
  fs::create_directories(dir);
  const fs::path family = dir / "tight-v1.yaml";
  std::ofstream(family) << "family: tight-v1\nsplits: {test: [0, 9]}\nroom: {shapes: [rectangle], size: [6, 6]}\n"
                           "path: {wall_clearance: 2.9}\nfeasibility: {draws: 3}\n";
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "made before";
  try {
    generate_split(scenario::load_family(family.string()), "test", 0, 2, out.string(), true);
    ADD_FAILURE() << "an infeasible family generated";
  } catch (const scenario::ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find("seed 0: no feasible draw in 3 tries"), std::string::npos) << what;
  }
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(out)) entries += e.path().filename() == "keep.txt" ? 1 : 100;
  EXPECT_EQ(entries, 1u) << "the folder holds only what it held before";
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << "staging left behind: " << e.path();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace follow::orchestrator
