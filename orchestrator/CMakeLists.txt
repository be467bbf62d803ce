cmake_minimum_required(VERSION 3.22)
project(orchestrator CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_dds REQUIRED)
find_package(follow_node REQUIRED)
find_package(follow_scenario REQUIRED)
find_package(reward_monitor REQUIRED)
find_package(sim_bridge REQUIRED)
find_package(actor_driver REQUIRED)
find_package(follow_policies REQUIRED)
find_package(a2c_agent REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs objdetect)
find_package(follow_scenarios REQUIRED)
find_package(follow_bag REQUIRED)
include(CTest)

# The pure tier: reports, the graph check, the sequencer and supervisor (time handed in),
# and the run directory's files.
follow_add_library(orchestrator_core
  SOURCES src/report.cpp src/exits.cpp src/graph.cpp src/sequencer.cpp src/supervisor.cpp src/run_dir.cpp src/recipes.cpp
  PUBLIC_DEPS reward_monitor::reward_monitor_core follow_episode::follow_episode
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# The episodes of a recorded bag, for replay.
follow_add_library(orchestrator_bag
  SOURCES src/bag_episodes.cpp
  PUBLIC_DEPS follow_episode::follow_episode
  PRIVATE_DEPS follow_bag::follow_bag follow_node::follow_node follow_interfaces::follow_interfaces)

# Plots of a run, drawn with OpenCV.
follow_add_library(orchestrator_plots
  SOURCES src/plots.cpp
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(orchestrator_plots SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Procedural scenarios checked by the oracle on ground truth, in process.
follow_add_library(orchestrator_procedural
  SOURCES src/procedural.cpp
  PUBLIC_DEPS follow_scenario::follow_scenario sim_bridge::sim_bridge_episode
  PRIVATE_DEPS reward_monitor::reward_monitor_core follow_policies::follow_policies actor_driver::actor_driver_map opencv_imgproc opencv_imgcodecs)
target_include_directories(orchestrator_procedural SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

follow_add_executable(follow_scenarios
  SOURCES src/follow_scenarios.cpp
  DEPS orchestrator_procedural actor_driver::actor_driver_map CLI11::CLI11)

# The command: main.cpp is its command line; launch plans the nodes, run runs them (DDS
# and processes only), summaries and bench write what runs leave behind, staged runs a
# staged recipe's stages one after the other, cpu_time reads what node processes use.
follow_add_executable(orchestrator
  SOURCES src/main.cpp src/launch.cpp src/run.cpp src/run_restart.cpp src/summaries.cpp src/exits_run.cpp src/bench.cpp src/deploy_check.cpp src/staged.cpp src/cpu_time.cpp
  DEPS orchestrator_core orchestrator_plots orchestrator_procedural orchestrator_bag follow_node::follow_node sim_bridge::sim_bridge_core
       a2c_agent::a2c_config a2c_agent::a2c_bf16 CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(orchestrator PRIVATE FOLLOW_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

follow_add_gtest(test_procedural SOURCES test/test_procedural.cpp DEPS orchestrator_procedural TIMEOUT 300
  DEFINITIONS FOLLOW_SCENARIOS_DIR="${FOLLOW_SCENARIOS_DIR}")
follow_add_gtest(test_report SOURCES test/test_report.cpp DEPS orchestrator_core)
follow_add_gtest(test_exits SOURCES test/test_exits.cpp DEPS orchestrator_core)
follow_add_gtest(test_graph SOURCES test/test_graph.cpp DEPS orchestrator_core)
follow_add_gtest(test_supervisor SOURCES test/test_supervisor.cpp DEPS orchestrator_core)
follow_add_gtest(test_run_dir SOURCES test/test_run_dir.cpp DEPS orchestrator_core)
follow_add_gtest(test_recipes SOURCES test/test_recipes.cpp DEPS orchestrator_core)
follow_add_gtest(test_plots SOURCES test/test_plots.cpp DEPS orchestrator_plots opencv_imgcodecs)

follow_export_package()
