cmake_minimum_required(VERSION 3.22)
project(a2c_agent CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_dds REQUIRED)
find_package(follow_node REQUIRED)
find_package(follow_episode REQUIRED)
find_package(follow_policies REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Torch REQUIRED)
include(CTest)

# glibc's allocator set for LibTorch (one call at start-up): no LibTorch itself.
follow_add_library(a2c_allocator SOURCES src/allocator.cpp)
# Returns and advantages: plain arithmetic, no tensors (cheap to build and test).
follow_add_library(a2c_returns SOURCES src/returns.cpp)
# Whether the update can run in bfloat16 here (the CPU's instructions, oneDNN's cap): no LibTorch.
follow_add_library(a2c_bf16 SOURCES src/bf16.cpp)
# Every training option, its checks, flags and file: no LibTorch, so the orchestrator
# binds the same flags and writes the same file.
follow_add_library(a2c_config
  SOURCES src/config.cpp
  PRIVATE_DEPS CLI11::CLI11 nlohmann_json::nlohmann_json)

# The network, the A2C update and the policy/checkpoint files: the only sources that
# include torch headers, besides the node.
follow_add_library(a2c_core
  SOURCES src/model.cpp src/a2c.cpp src/labels.cpp
  PUBLIC_DEPS a2c_returns a2c_config a2c_bf16 torch
  PRIVATE_DEPS follow_episode::follow_episode)

follow_add_executable(a2c_agent
  SOURCES src/main.cpp src/agent_node.cpp src/update_worker.cpp src/train_log.cpp
  DEPS a2c_core a2c_allocator follow_node::follow_node follow_policies::follow_policies CLI11::CLI11)

follow_add_executable(a2c_bench
  SOURCES bench/a2c_bench.cpp
  DEPS a2c_core a2c_allocator CLI11::CLI11)

follow_add_gtest(test_returns SOURCES test/test_returns.cpp DEPS a2c_returns)
follow_add_gtest(test_config SOURCES test/test_config.cpp DEPS a2c_config CLI11::CLI11)
follow_add_gtest(test_a2c SOURCES test/test_a2c.cpp DEPS a2c_core TIMEOUT 300)
if(BUILD_TESTING)
  # Asked for bfloat16 where oneDNN is capped below its bfloat16 instructions, as on a CPU
  # without them, the bench says so and measures the 32-bit update (the autocast would stop
  # the process with a oneDNN error); the JSON, its last line, says what it measured. On a
  # CPU that lacks them the line names the CPU instead of the cap.
  add_test(NAME a2c_bench.Bfloat16BelowItsInstructionsRunsIn32Bits
    COMMAND a2c_bench --bf16-update --repeats 3 --envs 2 --rollout 4 --json)
  set_tests_properties(a2c_bench.Bfloat16BelowItsInstructionsRunsIn32Bits PROPERTIES
    ENVIRONMENT "ONEDNN_MAX_CPU_ISA=AVX2"
    PASS_REGULAR_EXPRESSION "--bf16-update: [^\n]*; the update runs in 32 bits.*\"bf16_update\":false}"
    TIMEOUT 300)
endif()

# The shipped policy, what `orchestrator eval` runs when no policy is named: how it was
# trained and what it scores are in docs/results.md.
install(FILES policy/follow_a2c.pt DESTINATION share/${PROJECT_NAME}/policy)

follow_export_package(DEPENDENCIES Torch CLI11 nlohmann_json)
