#pragma once
// What every node's main() shares: the common flags (--namespace, --domain, --transport,
// --remap),
// the participant, the shutdown handlers, and one catch that prints one line naming the
// node. A node's main adds its own flags and hands run_node() what it does.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "follow_dds/participant.hpp"
#include "follow_node/shutdown.hpp"

namespace follow::node {

struct NodeFlags {
  std::string name;                     ///< the participant's, and the prefix of its error lines
  std::vector<std::string> namespaces;  ///< the environment(s) it serves
  std::optional<int> domain;
  std::string transport = "default";
  std::vector<std::string> remaps;      ///< "FROM:=TO", as ROS 2's --ros-args -r
  std::uint32_t shm_port_queue = 0;     ///< messages its shared-memory port holds (0: Fast DDS's 512)
};

/// --namespace (one; with `several`, a comma-separated list: a policy serving several
/// environments through one participant), --domain and --transport.
inline void add_node_flags(CLI::App& app, NodeFlags& flags, bool several = false) {
  if (several)
    app.add_option("--namespace", flags.namespaces, "ROS namespace of each environment served (default: /)")
        ->delimiter(',');
  else
    app.add_option("--namespace", flags.namespaces, "ROS namespace of the environment instance")->expected(1);
  app.add_option("--domain", flags.domain, "DDS domain id (default: ROS_DOMAIN_ID or 0)");
  app.add_option("--transport", flags.transport, "default | udp | xml")->capture_default_str();
  app.add_option("--remap,-r", flags.remaps,
                 "FROM:=TO: a topic of this node under another name, as ROS 2's -r (repeat it)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
}

/// Installs the shutdown handlers, makes the participant (in the one namespace, unless
/// the node serves several) and runs `body` with it. An exception is one line,
/// "NAME: what", and exit status 1.
inline int run_node(NodeFlags flags, bool several, const std::function<int(dds::Participant&)>& body) {
  try {
    dds::ParticipantOptions o;
    o.name = flags.name;
    o.domain_id = flags.domain;
    o.transport = dds::parse_transport_profile(flags.transport);
    if (flags.shm_port_queue > 0) o.shm_port_queue = flags.shm_port_queue;
    if (!several && !flags.namespaces.empty()) o.ros_namespace = flags.namespaces.front();
    for (const auto& r : flags.remaps) o.remaps.insert(dds::parse_remap(r, o.ros_namespace));
    install_shutdown_handlers();
    dds::Participant participant(o);
    return body(participant);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", flags.name.c_str(), e.what());
    return 1;
  }
}

}  // namespace follow::node
