#pragma once
// The policy's side of one environment instance: what any policy node (a baseline, the
// learned agent) reads and writes under one namespace. It pairs the parts of a step by
// their exact stamp (camera frame, the reward monitor's judgement of that state and, for
// policies that see the ground truth, odometry and the person's pose), keeps only steps
// of the episode and attempt of the last RESET, publishes the chosen command, and reports
// the policy's heartbeat in that namespace. One process can hold several (a batched
// policy): each has its own heartbeat, so the orchestrator sequences each environment on
// its own.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "follow_dds/participant.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_episode/episode_log.hpp"
#include "follow_episode/frame.hpp"
#include "follow_episode/pose.hpp"
#include "follow_episode/reset_gate.hpp"
#include "follow_episode/stamp_pairer.hpp"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/StepRewardPubSubTypes.h"
#include "follow_node/status.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"

namespace follow::node {

using PlanarPose = episode::Pose2;

using episode::EpisodeLog;
using episode::EpisodeRecord;
using episode::read_episode_log;

struct PolicyStep {
  std::int64_t time_ns = 0;
  std::uint32_t episode = 0;
  std::uint32_t attempt = 0;
  std::uint32_t step = 0;  ///< 0: the episode's initial state (reward 0)
  double reward = 0.0;     ///< Eq. 1 of the transition into this state
  bool running = true;     ///< false: the episode ended here; no action is expected
  std::uint8_t status = 0; ///< StepReward status and cause
  std::uint8_t cause = 0;
  std::uint64_t seed = 0;  ///< the seed of the episode's RESET
  std::string scenario;    ///< the scenario its RESET named (a pool's member, or the run's one)
  episode::Frame image;  ///< rgb8, as the camera sent it (checked: encoding, step, size)
  std::optional<PlanarPose> robot;   ///< ground truth, with EnvLinkOptions::ground_truth
  std::optional<PlanarPose> person;
  /// With the last step of an episode (running == false): the episode's whole record.
  std::optional<EpisodeRecord> finished;
};

struct EnvLinkOptions {
  std::string node_name = "policy";  ///< as the heartbeat names the node
  bool ground_truth = false;         ///< also read odometry and the person's pose
};

class EnvLink {
 public:
  EnvLink(dds::Participant& participant, std::string ros_namespace, EnvLinkOptions options = {});
  EnvLink(const EnvLink&) = delete;
  EnvLink& operator=(const EnvLink&) = delete;

  /// Lets `waiter` wake on any of this link's readers.
  void add_to(dds::Waiter& waiter);
  /// Takes everything that arrived and returns the steps now complete, oldest first.
  /// A RESET (not a repeat) starts a new episode. The last step of the episode before it
  /// can still complete after the RESET (topics are not ordered across writers): it is
  /// returned then, with that episode's id and record; any other step of an older episode
  /// is dropped.
  std::vector<PolicyStep> poll();
  /// Publishes one command on cmd_vel for the step last returned (`action`, the index
  /// of a discrete action, goes in the episode's record).
  void act(double linear, double angular, int action);
  /// The heartbeat (at its period, or at once when something changed).
  void report(const std::string& message = {});
  void report_stopping();

  const std::string& ros_namespace() const { return namespace_; }
  /// The episode and attempt of the last RESET.
  std::uint32_t episode() const { return record_.episode; }
  std::uint32_t attempt() const { return record_.attempt; }
  bool connected() const;

 private:
  Progress progress() const;

  std::string namespace_;
  EnvLinkOptions options_;
  dds::Reader<sensor_msgs::msg::ImagePubSubType> image_;
  dds::Reader<follow_msgs::msg::StepRewardPubSubType> reward_;
  dds::Reader<follow_msgs::msg::EpisodeControlPubSubType> control_;
  std::optional<dds::Reader<nav_msgs::msg::OdometryPubSubType>> odom_;
  std::optional<dds::Reader<geometry_msgs::msg::PoseStampedPubSubType>> person_;
  dds::Writer<geometry_msgs::msg::TwistPubSubType> cmd_;
  StatusReporter status_;
  episode::StampPairer<sensor_msgs::msg::Image, follow_msgs::msg::StepReward, PlanarPose, PlanarPose> pending_;
  EpisodeRecord record_;  ///< of the last RESET's episode: its id, and what was received and done so far
  std::optional<EpisodeRecord> ending_;  ///< the episode before the last RESET, not yet ended
  std::string scenario_, ending_scenario_;  ///< what the RESETs of record_ and ending_ named
  episode::ResetGate gate_;
  std::uint64_t rejected_ = 0;
};

}  // namespace follow::node
