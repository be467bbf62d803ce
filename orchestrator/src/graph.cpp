#include "orchestrator/graph.hpp"

#include <map>
#include <utility>

namespace follow::orchestrator {

std::vector<std::string> unmatched_endpoints(const std::vector<NodeEndpoints>& graph) {
  std::map<std::string, std::pair<int, int>> counts;  // topic -> {writers, readers}
  for (const auto& n : graph)
    for (const auto& e : n.endpoints) ++(e.writer ? counts[e.topic].first : counts[e.topic].second);
  std::vector<std::string> out;
  for (const auto& n : graph)
    for (const auto& e : n.endpoints) {
      const int want = e.writer ? counts[e.topic].second : counts[e.topic].first;
      if (e.matched >= want) continue;
      out.push_back(n.node + (e.writer ? " writes " : " reads ") + e.topic + (e.writer ? " to " : " from ") +
                    std::to_string(e.matched) + " of the " + std::to_string(want) +
                    (e.writer ? " readers" : " writers") + " in the graph");
    }
  return out;
}

}  // namespace follow::orchestrator
