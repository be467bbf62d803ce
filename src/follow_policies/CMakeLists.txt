cmake_minimum_required(VERSION 3.22)
project(follow_policies CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_episode REQUIRED)
find_package(follow_scenario REQUIRED)
find_package(follow_dds REQUIRED)
find_package(follow_node REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc objdetect)
include(CTest)

# The oracle and the safe oracle on plain poses and a world's plan view: no simulator, so
# the learner that takes them as its teacher links neither Bullet nor OSMesa.
follow_add_library(follow_policies
  SOURCES src/oracle.cpp src/clearance.cpp
  PUBLIC_DEPS follow_episode::follow_episode follow_scenario::follow_scenario)

# The classical vision followers: OpenCV's HOG person detector, and the colour tracker
# that re-detects with it, each driving with the oracle's controller.
follow_add_library(follow_vision
  SOURCES src/vision.cpp src/tracker.cpp
  PUBLIC_DEPS follow_policies
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_objdetect)
target_include_directories(follow_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

follow_add_executable(baseline_policy
  SOURCES src/baseline_policy.cpp
  DEPS follow_vision follow_node::follow_node CLI11::CLI11)

find_package(follow_scenarios REQUIRED)
follow_add_gtest(test_clearance SOURCES test/test_clearance.cpp DEPS follow_policies
  DEFINITIONS FOLLOW_SCENARIOS_WORLDS="${FOLLOW_SCENARIOS_DIR}/worlds")

follow_export_package(DEPENDENCIES follow_episode follow_scenario)
