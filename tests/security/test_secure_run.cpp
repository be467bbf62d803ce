// A whole run of two environments under DDS-Security, from a keystore `orchestrator
// keystore create` made: every node of it secured (ROS_SECURITY_* in its environment), the
// run completes, and a
// participant without credentials that publishes on the robot's cmd_vel throughout is
// never matched. A missing enclave under Enforce stops the run at once, naming it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "follow_dds/participant.hpp"
#include "common/files.hpp"
#include "follow_dds/process.hpp"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "reward_monitor/episode_csv.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using follow::testing::slurp;

class SecureRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("secure_run_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    domain_ = 140 + static_cast<int>((getpid() + 23) % 80);
    follow::proc::SpawnOptions o;
    o.log_file = (dir_ / "keystore.log").string();
    follow::proc::Child ks({ORCHESTRATOR, "keystore", "create", (dir_ / "ks").string()}, o);
    const auto st = ks.wait_for(60s);
    ASSERT_TRUE(st && st->ok()) << slurp(dir_ / "keystore.log");
  }
  void TearDown() override { fs::remove_all(dir_); }
  follow::proc::Child orchestrator(std::vector<std::string> args, const std::string& log,
                                   std::vector<std::string> env = {}) {
    args.insert(args.begin(), ORCHESTRATOR);
    follow::proc::SpawnOptions o;
    o.env = {"ROS_LOCALHOST_ONLY=1", "ROS_DOMAIN_ID=" + std::to_string(domain_), "ROS_SECURITY_ENABLE=true",
             "ROS_SECURITY_STRATEGY=Enforce", "ROS_SECURITY_KEYSTORE=" + (dir_ / "ks").string()};
    o.env.insert(o.env.end(), env.begin(), env.end());
    o.log_file = (dir_ / log).string();
    return follow::proc::Child(args, o);
  }
  fs::path dir_;
  int domain_ = 0;
};

TEST_F(SecureRun, ARunCompletesAndAStrangerOnCmdVelIsNeverMatched) {
  follow::dds::ParticipantOptions po;
  po.name = "stranger";
  po.domain_id = domain_;
  po.localhost_only = true;
  po.security_from_environment = false;
  follow::dds::Participant stranger(po);
  auto rogue = stranger.make_writer<geometry_msgs::msg::TwistPubSubType>("/env0/cmd_vel", follow::dds::QosPreset::kDefault);
  auto spy = stranger.make_reader<nav_msgs::msg::OdometryPubSubType>("/env0/odom", follow::dds::QosPreset::kDefault);
  // Two environments: nine secured participants, which connect only when started one by one.
  auto run = orchestrator({"eval", "test_base_square", "--policy", "oracle", "--episodes", "2", "--envs", "2",
                           "--realtime", "20", "--out", (dir_ / "run").string()},
                          "run.log");
  geometry_msgs::msg::Twist reverse;
  reverse.linear().x(-1.0);
  reverse.angular().z(1.5);
  int rogue_matched = 0, spy_matched = 0, spied = 0;
  nav_msgs::msg::Odometry o;
  const auto deadline = std::chrono::steady_clock::now() + 90s;
  while (!run.poll() && std::chrono::steady_clock::now() < deadline) {
    rogue.write(reverse);
    rogue_matched = std::max(rogue_matched, rogue.matched());
    spy_matched = std::max(spy_matched, spy.matched());
    while (spy.take(o)) ++spied;
    std::this_thread::sleep_for(50ms);
  }
  const auto st = run.wait_for(30s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish") << "\n" << slurp(dir_ / "run.log");
  EXPECT_EQ(rogue_matched, 0) << "the secured sim_bridge matched a writer without credentials";
  EXPECT_EQ(spy_matched, 0);
  EXPECT_EQ(spied, 0) << "odometry reached a reader without credentials";
  const auto csv = follow::reward::read_episode_csv((dir_ / "run" / "episodes.csv").string());
  ASSERT_EQ(csv.episodes.size(), 2u);
  for (const auto& e : csv.episodes) EXPECT_EQ(e.length, 150) << "the oracle failed: did the stranger steer?";
}

TEST_F(SecureRun, AMissingEnclaveUnderEnforceStopsTheRunNamingIt) {
  auto run = orchestrator({"eval", "test_base_square", "--policy", "oracle", "--episodes", "1", "--out",
                           (dir_ / "run").string()},
                          "run.log", {"ROS_SECURITY_ENCLAVE_OVERRIDE=/nobody"});
  const auto st = run.wait_for(60s);
  ASSERT_TRUE(st.has_value());
  EXPECT_FALSE(st->ok());
  const std::string log = slurp(dir_ / "run.log");
  EXPECT_NE(log.find((dir_ / "ks" / "enclaves" / "nobody").string() + ": no enclave '/nobody'"), std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(dir_ / "run" / "episodes.csv")) << "nothing should have run";
}

}  // namespace
