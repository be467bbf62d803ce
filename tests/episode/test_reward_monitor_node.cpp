// The reward_monitor process over real DDS: episode control in, poses and contacts in,
// step rewards, episode metrics and the CSV out; malformed input rejected, not fatal.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/topics.hpp"
#include "follow_msgs/msg/ContactsPubSubTypes.h"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/EpisodeMetricsPubSubTypes.h"
#include "follow_msgs/msg/NodeStatusPubSubTypes.h"
#include "follow_msgs/msg/StepRewardPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "graph_test_util.hpp"
#include "node_test_util.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using follow::dds::QosPreset;
namespace topics = follow::topics;

constexpr std::int64_t kStep = 500'000'000;
namespace C = follow_msgs::msg::EpisodeControl_Constants;

class RewardMonitorProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = 120 + static_cast<int>(getpid() % 100);
    dir_ = fs::temp_directory_path() / ("reward_monitor_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    csv_ = (dir_ / "episodes.csv").string();
    participant_ = std::make_unique<follow::dds::Participant>(
        follow::testing::participant_options("test_driver", domain_, "/env0"));
    auto& p = *participant_;
    control_.emplace(p.make_writer<follow_msgs::msg::EpisodeControlPubSubType>(topics::kEpisodeControl, QosPreset::kDefault));
    odom_.emplace(p.make_writer<nav_msgs::msg::OdometryPubSubType>(topics::kOdom, QosPreset::kDefault, 64));
    person_.emplace(p.make_writer<geometry_msgs::msg::PoseStampedPubSubType>(topics::kPersonPose, QosPreset::kDefault, 64));
    contacts_.emplace(p.make_writer<follow_msgs::msg::ContactsPubSubType>(topics::kContacts, QosPreset::kDefault, 64));
    reward_.emplace(p.make_reader<follow_msgs::msg::StepRewardPubSubType>(topics::kStepReward, QosPreset::kDefault, 64));
    metrics_.emplace(p.make_reader<follow_msgs::msg::EpisodeMetricsPubSubType>(topics::kEpisodeMetrics, QosPreset::kDefault, 64));
    status_.emplace(p.make_reader<follow_msgs::msg::NodeStatusPubSubType>(topics::kNodeStatus, QosPreset::kDefault));
    node_.emplace(follow::testing::spawn_node({REWARD_MONITOR, "--csv", csv_, "--max-steps", "4"}, "/env0", domain_));
    control_->wait_for_matched(1, 20s);
    odom_->wait_for_matched(1, 20s);
    person_->wait_for_matched(1, 20s);
    contacts_->wait_for_matched(1, 20s);
    reward_->wait_for_matched(1, 20s);
    metrics_->wait_for_matched(1, 20s);
    ASSERT_EQ(follow::testing::wait_for_graph(p, *status_, {"reward_monitor"}, 20s), "");
  }
  void TearDown() override {
    if (node_) {
      const auto s = node_->stop();
      EXPECT_TRUE(s.ok()) << "reward_monitor " << s.describe();
    }
    fs::remove_all(dir_);
  }

  void control(std::uint8_t command, std::uint32_t episode) {
    follow_msgs::msg::EpisodeControl c;
    c.command(command);
    c.episode(episode);
    c.seed(1000 + episode);
    c.scenario("unit_square");
    control_->write(c);
    if (command == C::RESET) {
      ASSERT_TRUE(follow::testing::wait_for_resets(*status_, {"reward_monitor"}, ++resets_, 20s));
    }
  }
  // One step's parts: robot at the origin facing +x, person at (px, py).
  void step(std::int64_t t, double px, double py, std::uint8_t contact_kind = 0, double robot_x = 0.0) {
    nav_msgs::msg::Odometry o;
    o.header().stamp(follow::node::to_time(t));
    o.pose().pose().position().x(robot_x);
    o.pose().pose().orientation() = follow::node::from_yaw(0.0);
    odom_->write(o);
    geometry_msgs::msg::PoseStamped p;
    p.header().stamp(follow::node::to_time(t));
    p.pose().position().x(px);
    p.pose().position().y(py);
    p.pose().orientation() = follow::node::from_yaw(0.0);
    person_->write(p);
    follow_msgs::msg::Contacts c;
    c.header().stamp(follow::node::to_time(t));
    if (contact_kind != 0) {
      follow_msgs::msg::Contact k;
      k.kind(contact_kind);
      k.other("wall_north");
      c.contacts().push_back(k);
    }
    contacts_->write(c);
  }
  follow_msgs::msg::StepReward next_reward() {
    follow_msgs::msg::StepReward r;
    if (!follow::testing::take_within(*reward_, r, 10s)) ADD_FAILURE() << "no step reward within 10 s";
    return r;
  }
  // Waits (with a deadline, not a fixed sleep) for a heartbeat that satisfies `pred`.
  template <class Pred>
  bool status_where(Pred pred, std::chrono::duration<double> timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    follow_msgs::msg::NodeStatus st;
    while (std::chrono::steady_clock::now() < deadline) {
      while (status_->take(st))
        if (pred(st)) return true;
      status_->wait_for_data(std::chrono::milliseconds(50));
    }
    return false;
  }

  int domain_ = 0;
  std::uint32_t resets_ = 0;
  fs::path dir_;
  std::string csv_;
  std::unique_ptr<follow::dds::Participant> participant_;
  std::optional<follow::dds::Writer<follow_msgs::msg::EpisodeControlPubSubType>> control_;
  std::optional<follow::dds::Writer<nav_msgs::msg::OdometryPubSubType>> odom_;
  std::optional<follow::dds::Writer<geometry_msgs::msg::PoseStampedPubSubType>> person_;
  std::optional<follow::dds::Writer<follow_msgs::msg::ContactsPubSubType>> contacts_;
  std::optional<follow::dds::Reader<follow_msgs::msg::StepRewardPubSubType>> reward_;
  std::optional<follow::dds::Reader<follow_msgs::msg::EpisodeMetricsPubSubType>> metrics_;
  std::optional<follow::dds::Reader<follow_msgs::msg::NodeStatusPubSubType>> status_;
  std::optional<follow::proc::Child> node_;
};

namespace S = follow_msgs::msg::StepReward_Constants;

TEST_F(RewardMonitorProcess, JudgesAnEpisodeAndWritesItsMetrics) {
  control(C::RESET, 0);
  step(0, 2.0, 0.0);  // initial state: answered as step 0, not judged
  const auto r0 = next_reward();
  EXPECT_EQ(r0.step(), 0u);
  EXPECT_DOUBLE_EQ(r0.reward(), 0.0);
  EXPECT_DOUBLE_EQ(r0.distance(), 2.0);
  step(kStep, 3.0, 0.0);
  const auto r1 = next_reward();
  EXPECT_EQ(r1.step(), 1u);
  EXPECT_DOUBLE_EQ(r1.reward(), 5.0);
  EXPECT_DOUBLE_EQ(r1.distance_term(), -5.0);
  EXPECT_EQ(r1.header().stamp().nanosec(), 500'000'000u);
  step(2 * kStep, 2 * std::cos(0.5), 2 * std::sin(0.5));
  const auto r2 = next_reward();
  EXPECT_NEAR(r2.reward(), 5.0, 1e-9);
  EXPECT_NEAR(r2.bearing(), 0.5, 1e-12);
  step(3 * kStep, 2.0, 0.0);
  step(4 * kStep, 2.0, 0.0);
  next_reward();
  const auto last = next_reward();
  EXPECT_EQ(last.step(), 4u);
  EXPECT_EQ(last.status(), S::SUCCESS);
  EXPECT_EQ(last.cause(), S::CAUSE_STEP_LIMIT);

  follow_msgs::msg::EpisodeMetrics m;
  ASSERT_TRUE(metrics_->wait_for_data(10s));
  ASSERT_TRUE(metrics_->take(m));
  EXPECT_EQ(m.episode(), 0u);
  EXPECT_EQ(m.seed(), 1000u);
  EXPECT_EQ(m.scenario(), "unit_square");
  EXPECT_NEAR(m.accumulated_reward(), 5.0 + 5.0 + 10.0 + 10.0, 1e-9);
  EXPECT_EQ(m.length(), 4u);
  EXPECT_FALSE(m.failed());

  // The CSV already holds it: written before the metrics were published.
  std::ifstream in(csv_);
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  EXPECT_EQ(line.rfind("0,0,1000,unit_square,30,4,0,step_limit,", 0), 0u) << line;
}

TEST_F(RewardMonitorProcess, CollisionFailsAndMalformedInputIsRejectedNotFatal) {
  control(C::RESET, 5);
  step(0, 2.0, 0.0);
  EXPECT_EQ(next_reward().step(), 0u);  // the initial state
  // A robot pose with NaN: rejected, so step 1 waits for a valid robot pose.
  step(kStep, 2.0, 0.0, 0, std::nan(""));
  // Parts of step 2 carry different times: the person's is at 2.5 steps, never paired.
  nav_msgs::msg::Odometry o;
  o.header().stamp(follow::node::to_time(2 * kStep));
  o.pose().pose().orientation() = follow::node::from_yaw(0.0);
  odom_->write(o);
  geometry_msgs::msg::PoseStamped p;
  p.header().stamp(follow::node::to_time(5 * kStep / 2));
  p.pose().position().x(2.0);
  p.pose().orientation() = follow::node::from_yaw(0.0);
  person_->write(p);
  // The NaN pose has reached the node (its heartbeat counts it rejected) before the
  // valid step below is sent: the first answer after the initial state must be that
  // step's. An answer from the unpaired or rejected parts would come before it.
  ASSERT_TRUE(status_where([](const follow_msgs::msg::NodeStatus& st) { return st.rejected_messages() >= 1; }, 10s))
      << "the node never counted the NaN pose rejected";

  step(3 * kStep, 2.0, 0.0, 1 /* WALL */);
  const auto r = next_reward();
  EXPECT_EQ(follow::node::to_ns(r.header().stamp()), 3 * kStep) << "a step was answered from unpaired or rejected parts";
  EXPECT_EQ(r.step(), 1u);
  EXPECT_EQ(r.status(), S::FAILURE);
  EXPECT_EQ(r.cause(), S::CAUSE_COLLISION_WALL);
  follow_msgs::msg::EpisodeMetrics m;
  ASSERT_TRUE(metrics_->wait_for_data(10s));
  ASSERT_TRUE(metrics_->take(m));
  EXPECT_TRUE(m.failed());
  EXPECT_EQ(m.cause(), S::CAUSE_COLLISION_WALL);

  // The node is alive: it goes on reporting, after the episode, with what it refused counted.
  const std::uint32_t ended = m.episode();
  ASSERT_TRUE(status_where(
      [&](const follow_msgs::msg::NodeStatus& st) {
        return st.node() == "reward_monitor" && st.rejected_messages() >= 1 && st.episode() == ended;
      },
      10s));
  EXPECT_FALSE(node_->poll().has_value());
}

TEST(RewardMonitorFlags, BadFlagGetsOneLineAndNonZeroExit) {
  follow::proc::SpawnOptions o;
  o.capture_stdout = true;
  follow::proc::Child c({REWARD_MONITOR, "--alpha", "sideways"}, o);
  const auto s = c.wait_for(20s);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->code, 1);
  follow::proc::Child d({REWARD_MONITOR, "--max-steps", "0"}, o);
  EXPECT_EQ(d.wait_for(20s)->code, 1);
}

}  // namespace
