#pragma once
// A node's heartbeat: follow_msgs/NodeStatus on its namespace's status topic, at a steady
// wall-clock period (liveness is about the process, not simulated time) and at once on
// every change of state.
#include <chrono>
#include <cstdint>
#include <string>

#include "follow_dds/participant.hpp"
#include "follow_msgs/msg/NodeStatusPubSubTypes.h"

namespace follow::node {

enum class NodeState : std::uint8_t { kStarting = 0, kReady = 1, kRunning = 2, kError = 3, kStopping = 4 };

struct Progress {
  std::uint32_t episode = 0;
  std::uint32_t attempt = 0;
  std::uint32_t step = 0;
  std::uint32_t resets_handled = 0;
  std::uint64_t rejected = 0;
  bool connected = true;
};

class StatusReporter {
 public:
  /// Publishes on `ros_namespace`/status (the participant's namespace when empty) and
  /// lists the endpoints under that namespace: a process that serves several environments
  /// (a batched policy) has one reporter for each.
  StatusReporter(dds::Participant& participant, std::string node_name, std::string ros_namespace = {},
                 std::chrono::milliseconds period = std::chrono::milliseconds(250));
  /// Publishes when the period has passed, or at once when the state, the message, the
  /// episode or the resets handled changed (or `force`).
  void report(NodeState state, const Progress& progress, const std::string& message = {}, bool force = false);

 private:
  dds::Participant& participant_;
  std::string prefix_;  ///< endpoints reported: those whose topic starts with it
  dds::Writer<follow_msgs::msg::NodeStatusPubSubType> writer_;
  follow_msgs::msg::NodeStatus msg_;
  std::chrono::steady_clock::time_point last_{};
  std::chrono::milliseconds period_;
  bool first_ = true;
};

}  // namespace follow::node
