cmake_minimum_required(VERSION 3.22)
project(follow_scenario CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_episode REQUIRED)
find_package(follow_scenarios REQUIRED)
find_package(sdformat12 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED)
include(CTest)

follow_add_library(follow_scenario
  SOURCES src/world.cpp src/scenario.cpp src/shapes.cpp src/family.cpp src/procedural.cpp src/procedural_draw.cpp
    src/pool.cpp
  PUBLIC_DEPS Eigen3::Eigen follow_episode::follow_episode
  PRIVATE_DEPS sdformat12::sdformat12 yaml-cpp)
target_compile_definitions(follow_scenario PRIVATE
  FOLLOW_BUILTIN_MODELS_INSTALL="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/follow_scenario/models"
  FOLLOW_BUILTIN_MODELS_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/models"
  FOLLOW_SCENARIOS_INSTALL="${FOLLOW_SCENARIOS_DIR}")
add_compile_definitions(FOLLOW_SCENARIOS_DIR="${FOLLOW_SCENARIOS_DIR}")
install(DIRECTORY models DESTINATION ${CMAKE_INSTALL_DATADIR}/follow_scenario)

foreach(t world scenario procedural pool)
  follow_add_gtest(test_${t} SOURCES test/test_${t}.cpp DEPS follow_scenario
    DEFINITIONS FOLLOW_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
endforeach()

follow_export_package(DEPENDENCIES Eigen3 follow_episode)
