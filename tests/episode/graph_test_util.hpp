#pragma once
// Waiting, in a test that plays a node itself, until the nodes it spawned and the test's
// own participant are matched from both sides: the check the orchestrator makes before an
// episode. A reader matched to a writer does not mean the writer has matched the reader,
// and what a writer sends before that is lost.
#include <chrono>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "follow_dds/participant.hpp"
#include "follow_msgs/msg/NodeStatusPubSubTypes.h"
#include "orchestrator/graph.hpp"

namespace follow::testing {

/// Empty once every node in `nodes` has reported its endpoints and every pair among them
/// and `self`'s endpoints is matched both ways; on timeout, what was still unmatched.
inline std::string wait_for_graph(const dds::Participant& self,
                                  dds::Reader<follow_msgs::msg::NodeStatusPubSubType>& status,
                                  const std::set<std::string>& nodes, std::chrono::duration<double> timeout) {
  std::map<std::string, orchestrator::NodeEndpoints> heard;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::string missing;
  follow_msgs::msg::NodeStatus s;
  for (;;) {
    while (status.take(s)) {
      if (!nodes.count(s.node())) continue;
      auto& n = heard[s.node()];
      n.node = s.node();
      n.endpoints.clear();
      for (const auto& e : s.endpoints()) n.endpoints.push_back({e.topic(), e.writer(), static_cast<int>(e.matched())});
    }
    missing.clear();
    std::vector<orchestrator::NodeEndpoints> graph;
    for (const auto& name : nodes) {
      auto it = heard.find(name);
      if (it == heard.end()) {
        missing += (missing.empty() ? "" : "; ") + name + " sent no status";
      } else {
        graph.push_back(it->second);
      }
    }
    orchestrator::NodeEndpoints me{"the test", {}};
    for (const auto& e : self.endpoints()) me.endpoints.push_back({e.topic, e.writer, e.matched});
    graph.push_back(me);
    if (missing.empty())
      for (const auto& m : orchestrator::unmatched_endpoints(graph)) missing += (missing.empty() ? "" : "; ") + m;
    if (missing.empty() || std::chrono::steady_clock::now() > deadline) return missing;
    status.wait_for_data(std::chrono::milliseconds(50));
  }
}

}  // namespace follow::testing
