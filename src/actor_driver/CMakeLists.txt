cmake_minimum_required(VERSION 3.22)
project(actor_driver CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_scenario REQUIRED)
find_package(follow_dds REQUIRED)
find_package(follow_node REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
include(CTest)

# The pure core: script playback and episode timing; no DDS.
follow_add_library(actor_driver_core
  SOURCES src/script_player.cpp
  PUBLIC_DEPS follow_scenario::follow_scenario)
follow_add_library(actor_driver_map
  SOURCES src/scenario_map.cpp
  PUBLIC_DEPS actor_driver_core opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs)
target_include_directories(actor_driver_map SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

follow_add_executable(actor_driver
  SOURCES src/actor_driver_node.cpp
  DEPS actor_driver_core follow_node::follow_node CLI11::CLI11)

follow_add_gtest(test_script_player SOURCES test/test_script_player.cpp DEPS actor_driver_core
  DEFINITIONS GAZEBO_STYLE_WORLD="${CMAKE_CURRENT_SOURCE_DIR}/../follow_scenario/test/data/gazebo_style_actor.world")
follow_add_gtest(test_scenario_map SOURCES test/test_scenario_map.cpp DEPS actor_driver_map)

follow_export_package(DEPENDENCIES follow_scenario OpenCV)
