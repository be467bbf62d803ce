cmake_minimum_required(VERSION 3.22)
project(orchestrator CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_dds REQUIRED)
find_package(follow_scenario REQUIRED)
find_package(reward_monitor REQUIRED)
find_package(sim_bridge REQUIRED)
find_package(CLI11 REQUIRED)
include(CTest)

follow_add_library(orchestrator_core
  SOURCES src/report.cpp src/graph.cpp
  PUBLIC_DEPS reward_monitor::reward_monitor_core)

follow_add_executable(orchestrator
  SOURCES src/orchestrator.cpp
  DEPS orchestrator_core follow_dds::follow_node sim_bridge::sim_bridge_core actor_driver::actor_driver_core CLI11::CLI11)
target_compile_definitions(orchestrator PRIVATE FOLLOW_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

follow_add_executable(baseline_policy
  SOURCES src/baseline_policy.cpp
  DEPS sim_bridge::sim_bridge_episode follow_dds::follow_node CLI11::CLI11)

follow_add_gtest(test_report SOURCES test/test_report.cpp DEPS orchestrator_core)
follow_add_gtest(test_graph SOURCES test/test_graph.cpp DEPS orchestrator_core)

follow_export_package()
