#include "orchestrator/graph.hpp"

#include <gtest/gtest.h>

namespace follow::orchestrator {
namespace {

// The lockstep graph of one environment, every pair matched both ways.
std::vector<NodeEndpoints> connected_graph() {
  return {{"sim_bridge", {{"/env0/odom", true, 2}, {"/env0/cmd_vel", false, 1}, {"/env0/tf", true, 0}}},
          {"reward_monitor", {{"/env0/odom", false, 1}}},
          {"policy", {{"/env0/odom", false, 1}, {"/env0/cmd_vel", true, 1}}}};
}

TEST(Graph, ConnectedBothWaysIsEmpty) { EXPECT_TRUE(unmatched_endpoints(connected_graph()).empty()); }

TEST(Graph, AWriterThatMatchedOnlySomeReadersIsNamed) {
  auto g = connected_graph();
  g[0].endpoints[0].matched = 1;  // sim_bridge has not yet seen one of the two odometry readers
  const auto out = unmatched_endpoints(g);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], "sim_bridge writes /env0/odom to 1 of the 2 readers in the graph");
}

TEST(Graph, AReaderThatMatchedNoWriterIsNamed) {
  auto g = connected_graph();
  g[2].endpoints[0].matched = 0;
  const auto out = unmatched_endpoints(g);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], "policy reads /env0/odom from 0 of the 1 writers in the graph");
}

TEST(Graph, ExtraPeersOutsideTheGraphAndUnreadTopicsAreFine) {
  auto g = connected_graph();
  g[0].endpoints[0].matched = 3;  // rviz2 reads odometry too
  g[0].endpoints[2].matched = 1;  // and tf, which nobody in the graph reads
  EXPECT_TRUE(unmatched_endpoints(g).empty());
}

}  // namespace
}  // namespace follow::orchestrator
