// The actor_driver process over real DDS: driven only by the clock it receives, it
// publishes the person's pose and gait for every tick, stamped with that tick's time,
// exactly where the pure core says the person is.
#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "actor_driver/script_player.hpp"
#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/topics.hpp"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/PersonGaitPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "graph_test_util.hpp"
#include "node_test_util.hpp"
#include "follow_scenario/scenario.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"

namespace {

using namespace std::chrono_literals;
using follow::dds::QosPreset;
namespace topics = follow::topics;
namespace C = follow_msgs::msg::EpisodeControl_Constants;

TEST(ActorDriverProcess, PublishesThePoseOfEveryTickAtItsTime) {
  const int domain = 20 + static_cast<int>(getpid() % 80);
  follow::dds::Participant p(follow::testing::participant_options("test_clock", domain, "/env1"));
  auto clock = p.make_writer<rosgraph_msgs::msg::ClockPubSubType>(topics::kClock, QosPreset::kDefault, 16);
  auto control = p.make_writer<follow_msgs::msg::EpisodeControlPubSubType>(topics::kEpisodeControl, QosPreset::kDefault);
  auto pose = p.make_reader<geometry_msgs::msg::PoseStampedPubSubType>(topics::kPersonPose, QosPreset::kDefault, 64);
  auto gait = p.make_reader<follow_msgs::msg::PersonGaitPubSubType>(topics::kPersonGait, QosPreset::kDefault, 64);
  auto node_status = p.make_reader<follow_msgs::msg::NodeStatusPubSubType>(topics::kNodeStatus, QosPreset::kDefault, 64);
  auto node = follow::testing::spawn_node({ACTOR_DRIVER, "test_base_square"}, "/env1", domain);
  clock.wait_for_matched(1, 20s);
  control.wait_for_matched(1, 20s);
  pose.wait_for_matched(1, 20s);
  ASSERT_EQ(follow::testing::wait_for_graph(p, node_status, {"actor_driver"}, 20s), "");

  follow_msgs::msg::EpisodeControl reset;
  reset.command(C::RESET);
  reset.episode(3);
  reset.seed(1001);
  control.write(reset);
  ASSERT_TRUE(follow::testing::wait_for_resets(node_status, {"actor_driver"}, 1, 20s));

  // What the core says, for the same scenario, seed and episode.
  const auto scenario = follow::scenario::load_scenario(follow::scenario::resolve_scenario("test_base_square"));
  const follow::actor::ScriptPlayer player(scenario.script, scenario.stride_length);
  follow::actor::ActorEpisode episode(player);
  episode.reset(0.0, follow::actor::draw_variation(scenario.randomize, 1001, 3));

  for (int k = 0; k <= 4; ++k) {
    const std::int64_t ns = k * 500'000'000LL;
    rosgraph_msgs::msg::Clock tick;
    tick.clock(follow::node::to_time(ns));
    clock.write(tick);
    ASSERT_TRUE(pose.wait_for_data(10s)) << "no person pose for tick " << k;
    geometry_msgs::msg::PoseStamped got;
    ASSERT_TRUE(pose.take(got));
    EXPECT_EQ(follow::node::to_ns(got.header().stamp()), ns);
    EXPECT_EQ(got.header().frame_id(), "world");
    const auto expected = episode.state_at(static_cast<double>(ns) * 1e-9);
    EXPECT_DOUBLE_EQ(got.pose().position().x(), expected.X_WH.translation().x()) << "tick " << k;
    EXPECT_DOUBLE_EQ(got.pose().position().y(), expected.X_WH.translation().y()) << "tick " << k;
    ASSERT_TRUE(gait.wait_for_data(10s));
    follow_msgs::msg::PersonGait g;
    ASSERT_TRUE(gait.take(g));
    EXPECT_EQ(follow::node::to_ns(g.header().stamp()), ns);
    EXPECT_DOUBLE_EQ(g.phase(), expected.walk_phase);
    EXPECT_TRUE(g.walking());
  }
  const auto status = node.stop();
  EXPECT_TRUE(status.ok()) << status.describe();
}

TEST(ActorDriverProcess, UnknownScenarioIsOneLineAndNonZeroExit) {
  follow::proc::Child c({ACTOR_DRIVER, "no_such_scenario"});
  const auto s = c.wait_for(20s);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->code, 1);
}

}  // namespace
