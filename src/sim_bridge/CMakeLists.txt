cmake_minimum_required(VERSION 3.22)
project(sim_bridge CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_description REQUIRED)
find_package(follow_scenario REQUIRED)
find_package(actor_driver REQUIRED)
find_package(follow_dds REQUIRED)
find_package(follow_node REQUIRED)
find_package(follow_policies REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
include(CTest)

# What the robot's URDF says (footprint, drive limits, camera): urdfdom alone, so a node
# that drives a real robot (follow_deploy) reads the same file without the simulator.
follow_add_library(sim_robot_model
  SOURCES src/robot_model.cpp
  PUBLIC_DEPS follow_scenario::follow_scenario
  PRIVATE_DEPS urdfdom::urdfdom_model tinyxml2::tinyxml2)
target_compile_definitions(sim_robot_model PUBLIC
  FOLLOW_DEFAULT_URDF="${FOLLOW_DESCRIPTION_DIR}/urdf/tiago_base.urdf")

# The pure core: physics and renderer on the robot model; no DDS.
follow_add_library(sim_bridge_core
  SOURCES src/physics.cpp src/renderer.cpp src/osmesa_renderer.cpp
  PUBLIC_DEPS sim_robot_model
  PRIVATE_DEPS BulletCollision LinearMath PkgConfig::OSMESA)
target_include_directories(sim_bridge_core SYSTEM PRIVATE "${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}")
find_package(follow_scenarios REQUIRED)
add_compile_definitions(FOLLOW_SCENARIOS_WORLDS="${FOLLOW_SCENARIOS_DIR}/worlds")

# One environment in one process (node, tools and benchmarks share it).
follow_add_library(sim_bridge_episode
  SOURCES src/episode_sim.cpp
  PUBLIC_DEPS sim_bridge_core actor_driver::actor_driver_core)

follow_add_executable(sim_frames
  SOURCES src/sim_frames.cpp
  DEPS sim_bridge_episode follow_policies::follow_policies actor_driver::actor_driver_map follow_node::follow_node opencv_imgcodecs opencv_imgproc opencv_videoio CLI11::CLI11)

follow_add_executable(sim_bridge
  SOURCES src/main.cpp src/sim_bridge_node.cpp
  DEPS sim_bridge_episode follow_node::follow_node CLI11::CLI11)

follow_add_executable(sim_bench
  SOURCES bench/sim_bench.cpp
  DEPS sim_bridge_episode follow_policies::follow_policies follow_node::follow_node CLI11::CLI11)

foreach(t robot_model physics renderer)
  follow_add_gtest(test_${t} SOURCES test/test_${t}.cpp DEPS sim_bridge_core
    DEFINITIONS FOLLOW_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
endforeach()

follow_add_gtest(test_episode_sim SOURCES test/test_episode_sim.cpp DEPS sim_bridge_episode)

follow_export_package(DEPENDENCIES follow_scenario actor_driver)
