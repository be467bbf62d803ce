cmake_minimum_required(VERSION 3.22)
project(follow_episode CXX)
find_package(follow_cmake REQUIRED)
find_package(nlohmann_json REQUIRED)
include(CTest)

# The bottom tier: plain values and rules, no DDS, no simulator (nlohmann-json, header-only,
# reads and writes the episode log).
follow_add_library(follow_episode
  SOURCES src/random.cpp src/outcome.cpp src/params.cpp src/episode_log.cpp
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

follow_add_gtest(test_episode SOURCES test/test_episode.cpp DEPS follow_episode)

follow_export_package()
