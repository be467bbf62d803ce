cmake_minimum_required(VERSION 3.22)
project(reward_monitor CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_episode REQUIRED)
find_package(follow_dds REQUIRED)
find_package(follow_node REQUIRED)
find_package(CLI11 REQUIRED)
include(CTest)

# The pure core: no DDS, no generated types.
follow_add_library(reward_monitor_core
  SOURCES src/reward.cpp src/judge.cpp src/metrics.cpp src/episode_csv.cpp
          src/episode_monitor.cpp
  PUBLIC_DEPS follow_episode::follow_episode)

follow_add_executable(reward_monitor
  SOURCES src/main.cpp src/reward_monitor_node.cpp
  DEPS reward_monitor_core follow_node::follow_node CLI11::CLI11)

foreach(t reward judge metrics episode_csv step_assembler episode_monitor)
  follow_add_gtest(test_${t} SOURCES test/test_${t}.cpp DEPS reward_monitor_core)
endforeach()

follow_export_package(DEPENDENCIES follow_episode)
