#pragma once
// The thin DDS node around EpisodeMonitor: converts messages to core values and back.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "follow_dds/participant.hpp"
#include "follow_episode/reset_gate.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_msgs/msg/ContactsPubSubTypes.h"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/EpisodeMetricsPubSubTypes.h"
#include "follow_msgs/msg/StepRewardPubSubTypes.h"
#include "follow_node/status.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "reward_monitor/episode_csv.hpp"
#include "reward_monitor/episode_monitor.hpp"

namespace follow::reward {

class RewardMonitorNode {
 public:
  /// Declares every topic the node reads and writes. `csv_path` empty: no CSV.
  RewardMonitorNode(dds::Participant& participant, const MonitorParams& params,
                    const std::string& csv_path);
  /// Runs until SIGINT/SIGTERM; returns the process exit code.
  int spin();

 private:
  void drain();
  void on_control(const follow_msgs::msg::EpisodeControl& control);
  void publish(const StepOutcome& outcome);
  void reject(const std::string& why);

  // Inputs.
  dds::Reader<nav_msgs::msg::OdometryPubSubType> odom_;
  dds::Reader<geometry_msgs::msg::PoseStampedPubSubType> person_;
  dds::Reader<follow_msgs::msg::ContactsPubSubType> contacts_;
  dds::Reader<follow_msgs::msg::EpisodeControlPubSubType> control_;
  // Outputs.
  dds::Writer<follow_msgs::msg::StepRewardPubSubType> reward_;
  dds::Writer<follow_msgs::msg::EpisodeMetricsPubSubType> metrics_;
  node::StatusReporter status_;

  dds::Waiter waiter_;
  EpisodeMonitor monitor_;
  std::unique_ptr<EpisodeCsv> csv_;
  std::uint64_t rejected_ = 0;
  episode::ResetGate gate_;
  std::string last_problem_;
};

}  // namespace follow::reward
