cmake_minimum_required(VERSION 3.22)
project(follow_deploy CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_dds REQUIRED)
find_package(follow_node REQUIRED)
find_package(follow_episode REQUIRED)
find_package(follow_policies REQUIRED)
find_package(sim_bridge REQUIRED)
find_package(a2c_agent REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
include(CTest)

# The pure core, no DDS and no LibTorch: camera frames of any encoding and size into the
# policy's 128x128 rgb8 view, and the safety layer, on time handed in.
follow_add_library(deploy_core
  SOURCES src/image_input.cpp src/safety.cpp
  PUBLIC_DEPS follow_episode::follow_episode
  PRIVATE_DEPS opencv_core opencv_imgproc)
target_include_directories(deploy_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The policy file stepped one frame at a time with its LSTM state kept: the only source
# here that includes torch headers.
follow_add_library(deploy_policy
  SOURCES src/policy_runner.cpp
  PUBLIC_DEPS follow_episode::follow_episode
  PRIVATE_DEPS a2c_agent::a2c_core)

follow_add_executable(follow_deploy
  SOURCES src/main.cpp src/deploy_node.cpp
  DEPS deploy_core deploy_policy a2c_agent::a2c_allocator sim_bridge::sim_robot_model follow_policies::follow_vision
       follow_node::follow_node CLI11::CLI11)

# Frame-in to command-out through DDS, against the node installed beside it.
follow_add_executable(deploy_bench
  SOURCES bench/deploy_bench.cpp
  DEPS follow_node::follow_node CLI11::CLI11)

follow_add_gtest(test_image_input SOURCES test/test_image_input.cpp DEPS deploy_core)
follow_add_gtest(test_safety SOURCES test/test_safety.cpp DEPS deploy_core)
follow_add_gtest(test_policy_runner SOURCES test/test_policy_runner.cpp DEPS deploy_policy a2c_agent::a2c_core TIMEOUT 120
  DEFINITIONS FOLLOW_SHIPPED_POLICY="${a2c_agent_DIR}/../policy/follow_a2c.pt")

follow_export_package(DEPENDENCIES follow_episode)
