// A recorded episode read by programs nobody in this workspace wrote: `orchestrator eval
// --record` writes a bag, and check_bag.mjs reads it with @mcap/core and
// @foxglove/rosmsg2-serialization (npm), decodes every message and recomputes each
// episode's observation hash from the bag's frames and rewards. The hash must equal the
// one the policy logged from what it received over DDS: the bag holds, byte for byte, the
// frames the simulator rendered.
#include <gtest/gtest.h>

#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include "common/files.hpp"
#include "common/processes.hpp"
#include "follow_dds/process.hpp"
#include "reward_monitor/episode_csv.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using follow::testing::children_named;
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

  // The reader, installed from npm once into the build tree.
  static void install_reader() {
    const fs::path check = BAG_CHECK_DIR;
    if (fs::exists(check / "node_modules" / "@mcap" / "core" / "package.json")) return;
    const auto st = run({"npm", "install", "--no-audit", "--no-fund", "--prefix", check.string()},
                        check / "npm-install.log", 240s);
    ASSERT_TRUE(st.ok()) << "npm install in " << check << " " << st.describe()
                         << " (this test needs Node.js and npm: docker/install-deps.sh installs them):\n"
                         << slurp(check / "npm-install.log");
  }

  // check_bag.mjs on the bag of a 2-episode, 2-environment run in `out`: both episodes
  // (one per environment) match the policy's log, and every topic is there, as its ROS
  // type, with every frame and every reward the policy got. Its report into `result`.
  void expect_every_frame(const fs::path& out, std::string& result) {
    const fs::path check = BAG_CHECK_DIR;
    const auto st = run({"node", (check / "check_bag.mjs").string(), (out / "bag").string(),
                         (out / "actions.jsonl").string()},
                        dir_ / "check.json", 120s);
    result = slurp(dir_ / "check.json");
    ASSERT_TRUE(st.ok()) << "check_bag.mjs " << st.describe() << ":\n" << result;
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
  }

  fs::path dir_;
};

TEST_F(BagRecord, AnEpisodesBagReadsBackWithForeignReadersFrameForFrame) {
  ASSERT_NO_FATAL_FAILURE(install_reader());
  const fs::path out = dir_ / "run";
  const auto eval = run({ORCHESTRATOR, "eval", "test_base_square", "--policy", "oracle", "--episodes", "2", "--envs",
                         "2", "--record", "--out", out.string()},
                        dir_ / "orchestrator.log", 120s);
  ASSERT_TRUE(eval.ok()) << eval.describe() << "\n" << slurp(dir_ / "orchestrator.log");
  ASSERT_TRUE(fs::exists(out / "bag" / "metadata.yaml"));
  EXPECT_TRUE(fs::exists(out / "bag" / "bag_0.mcap"));

  std::string result;
  ASSERT_NO_FATAL_FAILURE(expect_every_frame(out, result));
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

TEST_F(BagRecord, ARecorderStarvedOfCpuMidRunStillRecordsEveryFrame) {
  // A recorder that gets no CPU for a while, as on a loaded machine: once frames are in
  // its bag it is put under SCHED_IDLE and every core is kept busy for 3 s, while the
  // lockstep run goes on. With the recorder's readers keeping the last 64 frames and
  // sim_bridge the last 4, this lost most of a run's frames (29 and 49 of 151 reached the
  // bag); with the readers keeping all but sim_bridge still 4, 7 to 8 in 2 runs of 3. It
  // must lose none.
  ASSERT_NO_FATAL_FAILURE(install_reader());
  const fs::path out = dir_ / "run";
  follow::proc::SpawnOptions o;
  o.env = {"ROS_LOCALHOST_ONLY=1"};
  o.log_file = (dir_ / "orchestrator.log").string();
  follow::proc::Child eval({ORCHESTRATOR, "eval", "test_base_square", "--policy", "oracle", "--episodes", "2",
                            "--envs", "2", "--record", "--out", out.string()},
                           o);
  pid_t recorder = -1;
  const auto give_up = std::chrono::steady_clock::now() + 90s;
  while (std::chrono::steady_clock::now() < give_up && !eval.poll()) {
    if (recorder < 0)
      if (const auto found = children_named(eval.pid(), "bag_recorder"); !found.empty()) recorder = found.front();
    std::error_code ec;
    const auto bytes = fs::file_size(out / "bag" / "bag_0.mcap", ec);
    if (recorder > 0 && !ec && bytes > 768 * 1024) break;  // its first chunk is on disk: it records
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GT(recorder, 0) << "no bag_recorder child of the orchestrator recording into " << out / "bag" << "\n"
                         << slurp(dir_ / "orchestrator.log");
  // Every thread of the recorder under `policy`; how many.
  auto schedule = [recorder](int policy) {
    int n = 0;
    std::error_code ec;
    for (const auto& task : fs::directory_iterator(fs::path("/proc") / std::to_string(recorder) / "task", ec)) {
      sched_param none{};
      if (sched_setscheduler(static_cast<pid_t>(std::stol(task.path().filename().string())), policy, &none) == 0) ++n;
    }
    return n;
  };
  ASSERT_GT(schedule(SCHED_IDLE), 0) << "could not put bag_recorder (pid " << recorder << ") under SCHED_IDLE";
  {
    std::atomic<bool> spin{true};
    std::vector<std::thread> busy;
    for (unsigned i = 0; i < std::max(1u, std::thread::hardware_concurrency()); ++i)
      busy.emplace_back([&spin] {
        while (spin.load(std::memory_order_relaxed)) {
        }
      });
    std::this_thread::sleep_for(3s);
    spin = false;
    for (auto& t : busy) t.join();
  }
  schedule(SCHED_OTHER);  // on a machine busy with other work, SCHED_IDLE would starve it for good
  auto st = eval.wait_for(120s);
  if (!st) st = eval.stop();
  ASSERT_TRUE(st->ok()) << st->describe() << "\n" << slurp(dir_ / "orchestrator.log");
  std::string result;
  ASSERT_NO_FATAL_FAILURE(expect_every_frame(out, result));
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
