// baseline_policy: the non-learned policies, over the same topics as the learned one.
// For every step whose observation (camera frame, odometry, person pose, and the reward
// monitor's answer, step 0 included) is complete and still running, it publishes one of
// the paper's three actions on cmd_vel. Parts pair by exact time stamp; the simulation
// clock runs on across episodes, so a late part of the last episode pairs with nothing.
//   oracle: turns toward the ground-truth person, walks when farther than 2 m (the upper
//           bound, and the check that a scenario is feasible at all);
//   random: a uniformly random action each step, seeded per episode (the floor).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <random>

#include "follow_dds/participant.hpp"
#include "follow_dds/topics.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/StepRewardPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "follow_node/shutdown.hpp"
#include "follow_node/status.hpp"
#include "follow_scenario/random.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sim_bridge/episode_sim.hpp"

namespace {

namespace dds = follow::dds;
namespace topics = follow::topics;
using dds::QosPreset;
using namespace std::chrono_literals;

struct Slot {
  bool image = false;
  std::optional<follow::sim::BasePose> robot;
  std::optional<Eigen::Vector3d> person;
  std::optional<bool> running;  // from the reward monitor
};

class BaselinePolicy {
 public:
  BaselinePolicy(dds::Participant& p, std::string kind)
      : kind_(std::move(kind)),
        image_(p.make_reader<sensor_msgs::msg::ImagePubSubType>(topics::kCameraImage, QosPreset::kDefault, 4)),
        odom_(p.make_reader<nav_msgs::msg::OdometryPubSubType>(topics::kOdom, QosPreset::kDefault, 16)),
        person_(p.make_reader<geometry_msgs::msg::PoseStampedPubSubType>(topics::kPersonPose, QosPreset::kDefault, 16)),
        reward_(p.make_reader<follow_msgs::msg::StepRewardPubSubType>(topics::kStepReward, QosPreset::kDefault, 16)),
        control_(p.make_reader<follow_msgs::msg::EpisodeControlPubSubType>(topics::kEpisodeControl, QosPreset::kDefault)),
        cmd_(p.make_writer<geometry_msgs::msg::TwistPubSubType>(topics::kCmdVel, QosPreset::kDefault)),
        status_(p, "policy") {
    waiter_.add(image_);
    waiter_.add(odom_);
    waiter_.add(person_);
    waiter_.add(reward_);
    waiter_.add(control_);
  }

  int spin() {
    while (!follow::node::shutdown_requested()) {
      waiter_.wait(100ms);
      follow_msgs::msg::EpisodeControl c;
      while (control_.take(c)) {
        if (c.command() == follow_msgs::msg::EpisodeControl_Constants::RESET &&
            !(resets_ > 0 && episode_ == c.episode() && attempt_ == c.attempt())) {  // not a repeat
          pending_.clear();
          episode_ = c.episode();
          attempt_ = c.attempt();
          rng_ = follow::scenario::component_rng(c.seed(), c.episode() * 1000u + c.attempt(), "policy.random");
          ++resets_;
          steps_ = 0;
        }
      }
      sensor_msgs::msg::Image img;
      while (image_.take(img)) pending_[follow::node::to_ns(img.header().stamp())].image = true;
      nav_msgs::msg::Odometry o;
      while (odom_.take(o))
        pending_[follow::node::to_ns(o.header().stamp())].robot =
            follow::sim::BasePose{o.pose().pose().position().x(), o.pose().pose().position().y(),
                                  follow::node::yaw_of(o.pose().pose().orientation())};
      geometry_msgs::msg::PoseStamped p;
      while (person_.take(p))
        pending_[follow::node::to_ns(p.header().stamp())].person =
            Eigen::Vector3d(p.pose().position().x(), p.pose().position().y(), 0.0);
      follow_msgs::msg::StepReward r;
      while (reward_.take(r))
        pending_[follow::node::to_ns(r.header().stamp())].running =
            r.status() == follow_msgs::msg::StepReward_Constants::RUNNING;
      act();
      const bool connected = image_.matched() > 0 && odom_.matched() > 0 && person_.matched() > 0 &&
                             reward_.matched() > 0 && control_.matched() > 0 && cmd_.matched() > 0;
      status_.report(follow::node::NodeState::kRunning, {episode_, attempt_, steps_, resets_, 0, connected});
    }
    status_.report(follow::node::NodeState::kStopping, {episode_, attempt_, steps_, resets_, 0}, "shutdown", true);
    return 0;
  }

 private:
  void act() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      Slot& s = it->second;
      if (!(s.image && s.robot && s.person && s.running)) {
        ++it;
        continue;
      }
      if (*s.running) {
        int a = 0;
        if (kind_ == "oracle") {
          a = follow::sim::oracle_action(*s.robot, *s.person);
        } else {
          a = static_cast<int>(rng_() % 3);
        }
        geometry_msgs::msg::Twist tw;
        tw.linear().x(follow::sim::kPaperActions[a].linear);
        tw.angular().z(follow::sim::kPaperActions[a].angular);
        if (cmd_.matched() < 1) cmd_.wait_for_matched(1, std::chrono::seconds(30));  // sim_bridge hears it
        cmd_.write(tw);
        if (std::getenv("FOLLOW_POLICY_TRACE"))
          std::fprintf(stderr, "t=%lld robot=(%.3f,%.3f,%.3f) person=(%.3f,%.3f) action=%d\n",
                       static_cast<long long>(it->first), s.robot->x, s.robot->y, s.robot->yaw, s.person->x(),
                       s.person->y(), a);
        ++steps_;
      }
      it = pending_.erase(pending_.begin(), std::next(it));  // older partial steps are stale
    }
  }

  std::string kind_;
  dds::Reader<sensor_msgs::msg::ImagePubSubType> image_;
  dds::Reader<nav_msgs::msg::OdometryPubSubType> odom_;
  dds::Reader<geometry_msgs::msg::PoseStampedPubSubType> person_;
  dds::Reader<follow_msgs::msg::StepRewardPubSubType> reward_;
  dds::Reader<follow_msgs::msg::EpisodeControlPubSubType> control_;
  dds::Writer<geometry_msgs::msg::TwistPubSubType> cmd_;
  follow::node::StatusReporter status_;
  dds::Waiter waiter_;
  std::map<std::int64_t, Slot> pending_;
  std::mt19937_64 rng_;
  std::uint32_t episode_ = 0, attempt_ = 0, steps_ = 0, resets_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"baseline_policy: the oracle and random followers over DDS"};
  std::string kind = "oracle", transport = "default";
  follow::dds::ParticipantOptions participant;
  participant.name = "baseline_policy";
  std::optional<int> domain;
  app.add_option("--kind", kind, "oracle | random")->capture_default_str()->check(CLI::IsMember({"oracle", "random"}));
  app.add_option("--namespace", participant.ros_namespace, "ROS namespace of the environment instance")
      ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id (default: ROS_DOMAIN_ID or 0)");
  app.add_option("--transport", transport, "default | udp | xml")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    participant.domain_id = domain;
    participant.transport = follow::dds::parse_transport_profile(transport);
    follow::node::install_shutdown_handlers();
    follow::dds::Participant p(participant);
    BaselinePolicy node(p, kind);
    return node.spin();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "baseline_policy: %s\n", e.what());
    return 1;
  }
}
