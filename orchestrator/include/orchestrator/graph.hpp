#pragma once
// Whether the graph of nodes an orchestrator spawned is connected both ways. A reader that
// matched a writer says nothing about the writer having matched the reader, and a DDS
// writer sends only to the readers it has matched: the first observation of an episode
// written before that is lost, and a lockstep graph waits for it forever. So every pair is
// checked from both sides, from the counts each node reports.
#include <string>
#include <vector>

namespace follow::orchestrator {

struct Endpoint {
  std::string topic;
  bool writer = false;
  int matched = 0;
};

struct NodeEndpoints {
  std::string node;
  std::vector<Endpoint> endpoints;
};

/// One line per endpoint that matched fewer peers than the graph holds on its topic, e.g.
/// "sim_bridge writes /env0/odom to 1 of the 2 readers in the graph"; empty when every
/// writer has matched at least every reader of the graph on its topic and every reader
/// every writer. Extra peers (rviz2, `ros2 topic echo`) are fine; this holds only for
/// fresh processes, whose counts cannot include a peer that died.
std::vector<std::string> unmatched_endpoints(const std::vector<NodeEndpoints>& graph);

}  // namespace follow::orchestrator
