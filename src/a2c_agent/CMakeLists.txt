cmake_minimum_required(VERSION 3.22)
project(a2c_agent CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_dds REQUIRED)
find_package(sim_bridge REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Torch REQUIRED)
include(CTest)

# Returns and advantages: plain arithmetic, no tensors (cheap to build and test).
follow_add_library(a2c_returns SOURCES src/returns.cpp)
# The network, the A2C update and the policy/checkpoint files: the only sources that
# include torch headers, besides the node.
follow_add_library(a2c_core
  SOURCES src/model.cpp src/a2c.cpp
  PUBLIC_DEPS a2c_returns torch)

follow_add_executable(a2c_agent
  SOURCES src/a2c_agent_node.cpp
  DEPS a2c_core follow_dds::follow_node sim_bridge::sim_bridge_episode CLI11::CLI11)

follow_add_executable(a2c_bench
  SOURCES bench/a2c_bench.cpp
  DEPS a2c_core CLI11::CLI11)

follow_add_gtest(test_returns SOURCES test/test_returns.cpp DEPS a2c_returns)
follow_add_gtest(test_a2c SOURCES test/test_a2c.cpp DEPS a2c_core TIMEOUT 300)

# The shipped policy, what `orchestrator eval` runs when no policy is named: how it was
# trained and what it scores are in docs/results.md.
install(FILES policy/follow_a2c.pt DESTINATION share/${PROJECT_NAME}/policy)

follow_export_package(DEPENDENCIES Torch)
