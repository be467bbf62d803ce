cmake_minimum_required(VERSION 3.22)
project(follow_node CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_dds REQUIRED)
find_package(follow_interfaces REQUIRED)
find_package(follow_episode REQUIRED)
find_package(CLI11 REQUIRED)
include(CTest)

# What every node shares on top of the transport: message conversions, the heartbeat,
# shutdown, a node's main (node_main.hpp: the common flags, the participant, one catch),
# and env_link (a policy's side of one environment, handing it plain values).
follow_add_library(follow_node
  SOURCES src/convert.cpp src/status.cpp src/shutdown.cpp src/env_link.cpp
  PUBLIC_DEPS follow_dds::follow_dds follow_interfaces::follow_interfaces follow_episode::follow_episode CLI11::CLI11)

follow_add_gtest(test_convert SOURCES test/test_convert.cpp DEPS follow_node)

follow_export_package(DEPENDENCIES follow_dds follow_interfaces follow_episode CLI11)
