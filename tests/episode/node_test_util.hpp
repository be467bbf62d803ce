#pragma once
// What the tests that run nodes as processes share: a loopback participant in the test's
// own domain and namespace, a node spawned into the same, and taking with a timeout.
#include <chrono>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_msgs/msg/NodeStatusPubSubTypes.h"

namespace follow::testing {

inline dds::ParticipantOptions participant_options(const std::string& name, int domain, const std::string& ns) {
  dds::ParticipantOptions o;
  o.name = name;
  o.domain_id = domain;
  o.ros_namespace = ns;
  o.localhost_only = true;
  return o;
}

/// Spawns `argv` with --namespace and --domain appended, on loopback, one llvmpipe thread.
inline proc::Child spawn_node(std::vector<std::string> argv, const std::string& ns, int domain) {
  argv.insert(argv.end(), {"--namespace", ns, "--domain", std::to_string(domain)});
  proc::SpawnOptions options;
  options.env = {"ROS_LOCALHOST_ONLY=1", "LP_NUM_THREADS=0"};
  return proc::Child(argv, options);
}

template <class Reader, class Message>
bool take_within(Reader& reader, Message& msg, std::chrono::duration<double> timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (reader.take(msg)) return true;
    reader.wait_for_data(std::chrono::milliseconds(50));
  }
  return false;
}

/// Waits until every node in `nodes` reports at least `resets` RESETs handled: then START
/// may follow (topics are not ordered across writers). False on timeout.
inline bool wait_for_resets(dds::Reader<follow_msgs::msg::NodeStatusPubSubType>& status,
                            const std::set<std::string>& nodes, std::uint32_t resets,
                            std::chrono::duration<double> timeout) {
  std::map<std::string, std::uint32_t> seen;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  follow_msgs::msg::NodeStatus s;
  while (std::chrono::steady_clock::now() < deadline) {
    while (status.take(s)) seen[s.node()] = std::max(seen[s.node()], s.resets_handled());
    bool all = true;
    for (const auto& n : nodes) all = all && seen[n] >= resets;
    if (all) return true;
    status.wait_for_data(std::chrono::milliseconds(50));
  }
  return false;
}

}  // namespace follow::testing
