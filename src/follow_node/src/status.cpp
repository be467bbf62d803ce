#include "follow_node/status.hpp"

#include <unistd.h>

#include <cstring>

#include "follow_dds/names.hpp"
#include "follow_dds/topics.hpp"

namespace follow::node {

StatusReporter::StatusReporter(dds::Participant& participant, std::string node_name, std::string ros_namespace,
                               std::chrono::milliseconds period)
    : participant_(participant),
      prefix_(dds::qualify_ros_name(ros_namespace.empty() ? participant.ros_namespace() : ros_namespace,
                                    topics::kNodeStatus)),
      writer_(participant.make_writer<follow_msgs::msg::NodeStatusPubSubType>(prefix_, dds::QosPreset::kDefault)),
      period_(period) {
  prefix_.resize(prefix_.size() - std::strlen(topics::kNodeStatus));  // "/env0/status" -> "/env0/"
  msg_.node(std::move(node_name));
  msg_.pid(static_cast<std::uint32_t>(getpid()));
}

void StatusReporter::report(NodeState state, const Progress& progress, const std::string& message, bool force) {
  const auto now = std::chrono::steady_clock::now();
  const bool changed = first_ || msg_.state() != static_cast<std::uint8_t>(state) || msg_.message() != message ||
                       msg_.episode() != progress.episode || msg_.attempt() != progress.attempt ||
                       msg_.resets_handled() != progress.resets_handled || msg_.connected() != progress.connected;
  if (!force && !changed && now - last_ < period_) return;
  first_ = false;
  last_ = now;
  msg_.state(static_cast<std::uint8_t>(state));
  msg_.heartbeat(msg_.heartbeat() + 1);
  msg_.episode(progress.episode);
  msg_.attempt(progress.attempt);
  msg_.step(progress.step);
  msg_.resets_handled(progress.resets_handled);
  msg_.rejected_messages(progress.rejected);
  msg_.connected(progress.connected);
  msg_.message(message);
  msg_.endpoints().clear();
  for (const auto& e : participant_.endpoints()) {
    if (e.topic.compare(0, prefix_.size(), prefix_) != 0) continue;
    follow_msgs::msg::EndpointStatus s;
    s.topic(e.topic);
    s.type(e.type);
    s.writer(e.writer);
    s.matched(static_cast<std::uint32_t>(e.matched));
    msg_.endpoints().push_back(std::move(s));
  }
  writer_.write(msg_);
}

}  // namespace follow::node
