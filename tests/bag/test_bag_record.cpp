// A recorded episode read by programs nobody in this workspace wrote: `orchestrator eval
// --record` writes a bag, and check_bag.mjs reads it with @mcap/core and
// @foxglove/rosmsg2-serialization (npm), decodes every message and recomputes each
// episode's observation hash from the bag's frames and rewards. The hash must equal the
// one the policy logged from what it received over DDS: the bag holds, byte for byte, the
// frames the simulator rendered.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <algorithm>
#include <string>
#include <vector>

#include "common/files.hpp"
#include "follow_dds/process.hpp"
#include "reward_monitor/episode_csv.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using follow::testing::slurp;

// The first integer after "KEY": at or after `from`.
long number_after(const std::string& s, const std::string& key, std::size_t from = 0) {
  const auto at = s.find("\"" + key + "\":", from);
  if (at == std::string::npos) return -1;
  return std::strtol(s.c_str() + at + key.size() + 3, nullptr, 10);
}

class BagRecord : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("bag_record_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs a command to its end, its output into `log`; the exit status.
  static follow::proc::ExitStatus run(const std::vector<std::string>& argv, const fs::path& log,
                                      std::chrono::seconds timeout) {
    follow::proc::SpawnOptions o;
    o.env = {"ROS_LOCALHOST_ONLY=1"};
    o.log_file = log.string();
    follow::proc::Child child(argv, o);
    auto st = child.wait_for(timeout);
    if (!st) return child.stop();
    return *st;
  }
  fs::path dir_;
};

TEST_F(BagRecord, AnEpisodesBagReadsBackWithForeignReadersFrameForFrame) {
  // The reader, installed from npm once into the build tree.
  const fs::path check = BAG_CHECK_DIR;
  if (!fs::exists(check / "node_modules" / "@mcap" / "core" / "package.json")) {
    const auto st = run({"npm", "install", "--no-audit", "--no-fund", "--prefix", check.string()},
                        check / "npm-install.log", 240s);
    ASSERT_TRUE(st.ok()) << "npm install in " << check << " " << st.describe()
                         << " (this test needs Node.js and npm: docker/install-deps.sh installs them):\n"
                         << slurp(check / "npm-install.log");
  }
  const fs::path out = dir_ / "run";
  const auto eval = run({ORCHESTRATOR, "eval", "test_base_square", "--policy", "oracle", "--episodes", "2", "--envs",
                         "2", "--record", "--out", out.string()},
                        dir_ / "orchestrator.log", 120s);
  ASSERT_TRUE(eval.ok()) << eval.describe() << "\n" << slurp(dir_ / "orchestrator.log");
  ASSERT_TRUE(fs::exists(out / "bag" / "metadata.yaml"));
  EXPECT_TRUE(fs::exists(out / "bag" / "bag_0.mcap"));

  const auto st = run({"node", (check / "check_bag.mjs").string(), (out / "bag").string(),
                       (out / "actions.jsonl").string()},
                      dir_ / "check.json", 120s);
  const std::string result = slurp(dir_ / "check.json");
  ASSERT_TRUE(st.ok()) << "check_bag.mjs " << st.describe() << ":\n" << result;

  // Both episodes (one per environment), every frame and reward as the policy got them.
  EXPECT_EQ(number_after(result, "episodes_matching_the_policy_log"), 2) << result;
  const auto csv = follow::reward::read_episode_csv((out / "episodes.csv").string());
  ASSERT_EQ(csv.episodes.size(), 2u);
  long steps = 0;
  for (const auto& e : csv.episodes) steps += e.length + 1;  // the reset's frame, then one a step
  long frames = 0, rewards = 0;
  for (const char* ns : {"/env0", "/env1"}) {
    SCOPED_TRACE(ns);
    const std::string n(ns);
    for (const auto& [topic, type] :
         std::vector<std::pair<std::string, std::string>>{{"/camera/image_raw", "sensor_msgs/msg/Image"},
                                                          {"/odom", "nav_msgs/msg/Odometry"},
                                                          {"/tf", "tf2_msgs/msg/TFMessage"},
                                                          {"/person/pose", "geometry_msgs/msg/PoseStamped"},
                                                          {"/cmd_vel", "geometry_msgs/msg/Twist"},
                                                          {"/reward", "follow_msgs/msg/StepReward"},
                                                          {"/clock", "rosgraph_msgs/msg/Clock"}}) {
      const auto at = result.find("\"" + n + topic + "\": {\n   \"type\": \"" + type + "\"");
      ASSERT_NE(at, std::string::npos) << n + topic << " as " << type << "\n" << result;
      EXPECT_GT(number_after(result, "messages", at), 0) << n + topic;
    }
    frames += number_after(result, "messages", result.find("\"" + n + "/camera/image_raw\""));
    rewards += number_after(result, "messages", result.find("\"" + n + "/reward\""));
  }
  EXPECT_EQ(frames, steps);
  EXPECT_EQ(rewards, steps);
  EXPECT_NE(result.find("\"profile\": \"ros2\""), std::string::npos);
  EXPECT_NE(result.find("\"width\": 128,\n  \"height\": 128,\n  \"encoding\": \"rgb8\""), std::string::npos) << result;
  EXPECT_EQ(number_after(result, "streamed"), number_after(result, "messages", result.find("\"statistics\"")));
  EXPECT_NE(slurp(out / "logs" / "bag_recorder.log").find("bag_recorder: "), std::string::npos);

  // The bag replays: its episodes, read back in C++, are the run's episode log line for
  // line, and playing their actions again reproduces every frame and reward.
  const auto replay = run({ORCHESTRATOR, "replay", (out / "bag").string(), "--envs", "2", "--out",
                           (dir_ / "replay").string()},
                          dir_ / "replay.log", 120s);
  const std::string replay_log = slurp(dir_ / "replay.log");
  EXPECT_TRUE(replay.ok()) << replay.describe() << "\n" << replay_log;
  EXPECT_NE(replay_log.find("replay: 2 of 2 episodes reproduced their observations and rewards bit for bit"),
            std::string::npos)
      << replay_log;
  auto sorted_lines = [](const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    std::sort(lines.begin(), lines.end());
    return lines;
  };
  EXPECT_EQ(sorted_lines(slurp(dir_ / "replay" / "bag_episodes.jsonl")), sorted_lines(slurp(out / "actions.jsonl")));
}

TEST_F(BagRecord, ABagDirectoryInUseStopsTheRunAtStartNamingIt) {
  const fs::path out = dir_ / "run";
  fs::create_directories(out / "bag");
  std::ofstream(out / "bag" / "keep.txt") << "earlier\n";
  const auto st = run({ORCHESTRATOR, "eval", "test_base_square", "--policy", "oracle", "--episodes", "1", "--record",
                       "--out", out.string()},
                      dir_ / "orchestrator.log", 60s);
  EXPECT_FALSE(st.ok());
  const std::string log = slurp(dir_ / "orchestrator.log");
  EXPECT_NE(log.find("bag_recorder exited"), std::string::npos) << log;
  EXPECT_NE(log.find((out / "bag").string() + ": a bag directory must be new"), std::string::npos) << log;
  EXPECT_EQ(slurp(out / "bag" / "keep.txt"), "earlier\n");
}

}  // namespace
