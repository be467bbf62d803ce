// The environment graph in lockstep over real DDS: sim_bridge, actor_driver and
// reward_monitor as their own processes, this test as the policy (the oracle follower on
// the odometry and person pose it hears). Every observation answers the command before
// it, stamped with its step's time, and every step is judged.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <thread>

#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/topics.hpp"
#include "follow_msgs/msg/ContactsPubSubTypes.h"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/EpisodeMetricsPubSubTypes.h"
#include "follow_msgs/msg/StepRewardPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "graph_test_util.hpp"
#include "node_test_util.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "follow_episode/actions.hpp"
#include "follow_policies/oracle.hpp"
#include "sim_bridge/episode_sim.hpp"

namespace {

using namespace std::chrono_literals;
using follow::dds::QosPreset;
namespace topics = follow::topics;
namespace C = follow_msgs::msg::EpisodeControl_Constants;

using follow::testing::participant_options;
using follow::testing::spawn_node;
using follow::testing::take_within;

TEST(LockstepGraph, OracleEpisodeThroughThreeNodeProcesses) {
  const int domain = 140 + static_cast<int>(getpid() % 80);
  auto sim = spawn_node({SIM_BRIDGE, "train_base_square"}, "/env0", domain);
  auto actor = spawn_node({ACTOR_DRIVER, "train_base_square"}, "/env0", domain);
  auto judge = spawn_node({REWARD_MONITOR, "--max-steps", "30"}, "/env0", domain);
  follow::dds::Participant p(participant_options("test_policy", domain, "/env0"));
  auto control = p.make_writer<follow_msgs::msg::EpisodeControlPubSubType>(topics::kEpisodeControl, QosPreset::kDefault);
  auto cmd = p.make_writer<geometry_msgs::msg::TwistPubSubType>(topics::kCmdVel, QosPreset::kDefault);
  auto image = p.make_reader<sensor_msgs::msg::ImagePubSubType>(topics::kCameraImage, QosPreset::kDefault, 4);
  auto odom = p.make_reader<nav_msgs::msg::OdometryPubSubType>(topics::kOdom, QosPreset::kDefault, 16);
  auto person = p.make_reader<geometry_msgs::msg::PoseStampedPubSubType>(topics::kPersonPose, QosPreset::kDefault, 16);
  auto reward = p.make_reader<follow_msgs::msg::StepRewardPubSubType>(topics::kStepReward, QosPreset::kDefault, 64);
  auto metrics = p.make_reader<follow_msgs::msg::EpisodeMetricsPubSubType>(topics::kEpisodeMetrics, QosPreset::kDefault);
  auto status = p.make_reader<follow_msgs::msg::NodeStatusPubSubType>(topics::kNodeStatus, QosPreset::kDefault, 64);
  control.wait_for_matched(3, 30s);  // the three nodes
  cmd.wait_for_matched(1, 30s);
  image.wait_for_matched(1, 30s);
  reward.wait_for_matched(1, 30s);
  ASSERT_EQ(follow::testing::wait_for_graph(p, status, {"sim_bridge", "actor_driver", "reward_monitor"}, 30s), "");

  follow_msgs::msg::EpisodeControl reset;
  reset.command(C::RESET);
  reset.episode(0);
  reset.seed(77);
  reset.scenario("train_base_square");
  control.write(reset);
  ASSERT_TRUE(follow::testing::wait_for_resets(status, {"sim_bridge", "actor_driver", "reward_monitor"}, 1, 20s));
  follow_msgs::msg::EpisodeControl start = reset;
  start.command(C::START);
  control.write(start);

  sensor_msgs::msg::Image img;
  nav_msgs::msg::Odometry od;
  geometry_msgs::msg::PoseStamped pp;
  int judged = 0;
  bool finished = false;
  for (int k = 0; k <= 30 && !finished; ++k) {
    const std::int64_t t = k * 500'000'000LL;
    ASSERT_TRUE(take_within(image, img, 20s)) << "no image for step " << k;
    ASSERT_EQ(follow::node::to_ns(img.header().stamp()), t) << "stale or early frame at step " << k;
    EXPECT_EQ(img.width(), 128u);
    EXPECT_EQ(img.encoding(), "rgb8");
    ASSERT_EQ(img.data().size(), 128u * 128u * 3u);
    ASSERT_TRUE(take_within(odom, od, 10s));
    ASSERT_EQ(follow::node::to_ns(od.header().stamp()), t);
    do {
      ASSERT_TRUE(take_within(person, pp, 10s));
    } while (follow::node::to_ns(pp.header().stamp()) < t);
    ASSERT_EQ(follow::node::to_ns(pp.header().stamp()), t);
    follow_msgs::msg::StepReward r;  // step 0 is the initial state, answered but not judged
    ASSERT_TRUE(take_within(reward, r, 10s)) << "step " << k << " got no answer";
    EXPECT_EQ(r.step(), static_cast<std::uint32_t>(k));
    EXPECT_EQ(follow::node::to_ns(r.header().stamp()), t);
    if (k > 0) {
      ++judged;
      finished = r.status() != follow_msgs::msg::StepReward_Constants::RUNNING;
      if (finished) break;
    } else {
      EXPECT_DOUBLE_EQ(r.reward(), 0.0);
    }
    follow::sim::BasePose robot{od.pose().pose().position().x(), od.pose().pose().position().y(),
                                follow::node::yaw_of(od.pose().pose().orientation())};
    const int a = follow::policies::oracle_action(
        robot, Eigen::Vector3d(pp.pose().position().x(), pp.pose().position().y(), 0));
    geometry_msgs::msg::Twist tw;
    tw.linear().x(follow::episode::kPaperActions[a].linear);
    tw.angular().z(follow::episode::kPaperActions[a].angular);
    cmd.write(tw);
  }
  EXPECT_EQ(judged, 30);
  follow_msgs::msg::EpisodeMetrics m;
  ASSERT_TRUE(take_within(metrics, m, 10s));
  EXPECT_FALSE(m.failed()) << "the oracle failed: cause " << static_cast<int>(m.cause());
  EXPECT_EQ(m.length(), 30u);
  EXPECT_GT(m.accumulated_reward(), 0.0);
  for (auto* c : {&sim, &actor, &judge}) {
    const auto s = c->stop();
    EXPECT_TRUE(s.ok()) << s.describe();
  }
}

TEST(LockstepGraph, RealTimeModeStepsOnItsOwnAndBadCommandsAreRejected) {
  const int domain = 60 + static_cast<int>(getpid() % 40);
  // Twenty times faster than real time: a 0.5 s step every 25 ms, holding the last command.
  auto sim = spawn_node({SIM_BRIDGE, "train_base_square", "--realtime", "20"}, "/rt", domain);
  auto actor = spawn_node({ACTOR_DRIVER, "train_base_square"}, "/rt", domain);
  follow::dds::Participant p(participant_options("test_viewer", domain, "/rt"));
  auto cmd = p.make_writer<geometry_msgs::msg::TwistPubSubType>(topics::kCmdVel, QosPreset::kDefault);
  auto odom = p.make_reader<nav_msgs::msg::OdometryPubSubType>(topics::kOdom, QosPreset::kDefault, 64);
  cmd.wait_for_matched(1, 30s);
  odom.wait_for_matched(1, 30s);
  geometry_msgs::msg::Twist bad;
  bad.linear().x(std::nan(""));
  cmd.write(bad);  // rejected: the base holds its last (zero) command
  geometry_msgs::msg::Twist forward;
  forward.linear().x(0.8);
  cmd.write(forward);
  nav_msgs::msg::Odometry od;
  std::int64_t last = -1;
  int seen = 0;
  double fastest = 0.0;
  for (int i = 0; i < 40; ++i) {
    ASSERT_TRUE(take_within(odom, od, 10s)) << "real-time mode stopped publishing";
    const std::int64_t t = follow::node::to_ns(od.header().stamp());
    EXPECT_GT(t, last);
    last = t;
    fastest = std::max(fastest, od.twist().twist().linear().x());
    ++seen;
  }
  EXPECT_EQ(seen, 40);
  EXPECT_TRUE(std::isfinite(od.pose().pose().position().x()));
  EXPECT_NEAR(fastest, 0.8, 1e-6);  // it took the valid command (until a wall stopped it)
  EXPECT_FALSE(sim.poll().has_value());  // still running after the NaN
  for (auto* c : {&sim, &actor}) EXPECT_TRUE(c->stop().ok());
}

}  // namespace

namespace {

// A step waiting for a person who never comes (no actor_driver) still hears episode
// control: the RESET of another episode abandons it and is handled, where the node used to
// wait for the person for ever.
TEST(LockstepGraph, ASimBridgeWaitingForThePersonStillHandlesTheNextReset) {
  const int domain = 140 + static_cast<int>((getpid() + 41) % 80);
  auto sim = spawn_node({SIM_BRIDGE, "train_base_square"}, "/env0", domain);
  follow::dds::Participant p(participant_options("test_orchestrator", domain, "/env0"));
  auto control = p.make_writer<follow_msgs::msg::EpisodeControlPubSubType>(topics::kEpisodeControl, QosPreset::kDefault);
  auto status = p.make_reader<follow_msgs::msg::NodeStatusPubSubType>(topics::kNodeStatus, QosPreset::kDefault, 64);
  control.wait_for_matched(1, 30s);
  follow_msgs::msg::EpisodeControl c;
  c.command(C::RESET);
  c.episode(0);
  c.seed(5);
  c.scenario("train_base_square");
  control.write(c);
  ASSERT_TRUE(follow::testing::wait_for_resets(status, {"sim_bridge"}, 1, 20s));
  c.command(C::START);
  control.write(c);  // it publishes the clock and waits for the person's pose at t0
  c.command(C::RESET);
  c.episode(1);
  control.write(c);
  EXPECT_TRUE(follow::testing::wait_for_resets(status, {"sim_bridge"}, 2, 20s))
      << "the RESET of episode 1 was not handled while the node waited for the person";
  EXPECT_FALSE(sim.poll().has_value()) << "sim_bridge died";
}

}  // namespace
