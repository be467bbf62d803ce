cmake_minimum_required(VERSION 3.22)
project(follow_tests C CXX)
find_package(follow_cmake REQUIRED)
find_package(follow_interfaces REQUIRED)
find_package(follow_dds REQUIRED)
find_package(follow_node REQUIRED)
include(CTest)
include_directories(${CMAKE_CURRENT_SOURCE_DIR})  # common/ helpers for every test here

# follow_find_node(VAR package): the package, and in VAR its installed executable of the
# same name, which the process tests spawn.
function(follow_find_node var package)
  find_package(${package} REQUIRED)
  find_program(${var} ${package} HINTS "${${package}_DIR}/../../../bin" NO_DEFAULT_PATH REQUIRED)
endfunction()

if(BUILD_TESTING)
  # The Cyclone DDS peer is built from the very IDL files our types come from, with
  # Cyclone's own compiler: a peer nobody here wrote the wire code of.
  follow_generate_cyclone(TARGET cyclone_ros_types
    IDL_ROOT "${FOLLOW_INTERFACES_IDL_DIR}"
    FILES ${FOLLOW_INTERFACES_IDL_FILES})
  follow_add_executable(cyclone_peer NO_INSTALL
    SOURCES interop/cyclone_peer.cpp
    DEPS cyclone_ros_types)
  target_include_directories(cyclone_peer PRIVATE interop)

  follow_add_gtest(test_cyclone_interop
    SOURCES interop/test_cyclone_interop.cpp
    DEPS follow_dds::follow_dds follow_interfaces::follow_interfaces
    TIMEOUT 120)
  target_include_directories(test_cyclone_interop PRIVATE interop)
  target_compile_definitions(test_cyclone_interop PRIVATE
    CYCLONE_PEER="$<TARGET_FILE:cyclone_peer>")
  add_dependencies(test_cyclone_interop cyclone_peer)

  # follow_deploy as a robot runs it: frames in, commands out, the safety layer seen from
  # outside; a Cyclone DDS camera drives it too.
  follow_find_node(FOLLOW_DEPLOY_EXE follow_deploy)
  follow_add_gtest(test_deploy_node
    SOURCES deploy/test_deploy_node.cpp
    DEPS follow_dds::follow_dds follow_node::follow_node follow_interfaces::follow_interfaces
    DEFINITIONS FOLLOW_DEPLOY="${FOLLOW_DEPLOY_EXE}" CYCLONE_PEER="$<TARGET_FILE:cyclone_peer>"
    TIMEOUT 180)
  add_dependencies(test_deploy_node cyclone_peer)

  # Nodes as their own processes over DDS; the orchestrator's graph check tells when a
  # test and the nodes it spawned are matched both ways.
  find_package(orchestrator REQUIRED)
  follow_find_node(REWARD_MONITOR_EXE reward_monitor)
  follow_add_gtest(test_reward_monitor_node
    SOURCES episode/test_reward_monitor_node.cpp
    DEPS follow_node::follow_node orchestrator::orchestrator_core
    DEFINITIONS REWARD_MONITOR="${REWARD_MONITOR_EXE}"
    TIMEOUT 120)

  follow_find_node(ACTOR_DRIVER_EXE actor_driver)
  follow_add_gtest(test_actor_driver_node
    SOURCES episode/test_actor_driver_node.cpp
    DEPS follow_node::follow_node actor_driver::actor_driver_core orchestrator::orchestrator_core
    DEFINITIONS ACTOR_DRIVER="${ACTOR_DRIVER_EXE}"
    TIMEOUT 120)

  follow_find_node(SIM_BRIDGE_EXE sim_bridge)
  find_package(follow_policies REQUIRED)
  follow_add_gtest(test_lockstep_graph
    SOURCES episode/test_lockstep_graph.cpp
    DEPS follow_node::follow_node sim_bridge::sim_bridge_episode follow_policies::follow_policies orchestrator::orchestrator_core
    DEFINITIONS SIM_BRIDGE="${SIM_BRIDGE_EXE}" ACTOR_DRIVER="${ACTOR_DRIVER_EXE}" REWARD_MONITOR="${REWARD_MONITOR_EXE}"
    TIMEOUT 180)

  follow_find_node(ORCHESTRATOR_EXE orchestrator)
  find_package(a2c_agent REQUIRED)
  find_program(FOLLOW_SCENARIOS_EXE follow_scenarios HINTS "${orchestrator_DIR}/../../../bin" NO_DEFAULT_PATH REQUIRED)
  follow_add_gtest(test_orchestrator
    SOURCES episode/test_orchestrator.cpp
    DEPS follow_dds::follow_dds follow_node::follow_node follow_interfaces::follow_interfaces reward_monitor::reward_monitor_core
         orchestrator::orchestrator_core a2c_agent::a2c_config
    DEFINITIONS ORCHESTRATOR="${ORCHESTRATOR_EXE}" FOLLOW_SCENARIOS="${FOLLOW_SCENARIOS_EXE}"
    TIMEOUT 300)
  # Episodes as ROS 2 bags, read back with npm's MCAP and ROS 2 readers (Node.js).
  set(bag_check_dir "${CMAKE_CURRENT_BINARY_DIR}/bag_check")
  configure_file(bag/package.json "${bag_check_dir}/package.json" COPYONLY)
  configure_file(bag/check_bag.mjs "${bag_check_dir}/check_bag.mjs" COPYONLY)
  follow_add_gtest(test_bag_record
    SOURCES bag/test_bag_record.cpp
    DEPS follow_dds::follow_dds reward_monitor::reward_monitor_core
    DEFINITIONS ORCHESTRATOR="${ORCHESTRATOR_EXE}" BAG_CHECK_DIR="${bag_check_dir}"
    TIMEOUT 300)
  # A whole run under DDS-Security, a participant without credentials beside it.
  follow_add_gtest(test_secure_run
    SOURCES security/test_secure_run.cpp
    DEPS follow_dds::follow_dds follow_interfaces::follow_interfaces reward_monitor::reward_monitor_core
    DEFINITIONS ORCHESTRATOR="${ORCHESTRATOR_EXE}"
    TIMEOUT 240)
  follow_add_gtest(test_training
    SOURCES episode/test_training.cpp
    DEPS follow_dds::follow_dds follow_node::follow_node follow_interfaces::follow_interfaces reward_monitor::reward_monitor_core
         a2c_agent::a2c_config
    DEFINITIONS ORCHESTRATOR="${ORCHESTRATOR_EXE}" FOLLOW_SCENARIOS="${FOLLOW_SCENARIOS_EXE}"
    TIMEOUT 420)

  # orchestrator bench at its smallest: every part runs and bench.json holds every figure.
  follow_add_gtest(test_bench
    SOURCES episode/test_bench.cpp
    DEPS follow_dds::follow_dds follow_node::follow_node follow_interfaces::follow_interfaces reward_monitor::reward_monitor_core
    DEFINITIONS ORCHESTRATOR="${ORCHESTRATOR_EXE}"
    TIMEOUT 300)

  # The vision follower on frames the simulator renders (follow_policies itself stays off
  # the simulator, so its test of real frames lives here).
  find_package(follow_scenarios REQUIRED)
  follow_add_gtest(test_vision
    SOURCES policies/test_vision.cpp
    DEPS follow_policies::follow_vision sim_bridge::sim_bridge_core
    DEFINITIONS FOLLOW_SCENARIOS_WORLDS="${FOLLOW_SCENARIOS_DIR}/worlds")

  # The colour tracker (the vision baseline that follows) on rendered frames.
  follow_add_gtest(test_tracker
    SOURCES policies/test_tracker.cpp
    DEPS follow_policies::follow_vision sim_bridge::sim_bridge_core
    DEFINITIONS FOLLOW_SCENARIOS_WORLDS="${FOLLOW_SCENARIOS_DIR}/worlds")

  # The shipped policy file, pinned on a fixed subset of the held-out suite.
  follow_add_gtest(test_shipped_policy
    SOURCES policies/test_shipped_policy.cpp
    DEPS follow_dds::follow_dds follow_node::follow_node reward_monitor::reward_monitor_core
    DEFINITIONS ORCHESTRATOR="${ORCHESTRATOR_EXE}"
    TIMEOUT 900)

  # The policy nodes run where no simulator is: neither links Bullet or OSMesa, whatever
  # a change to a library they use pulls in.
  find_program(A2C_AGENT_EXE a2c_agent HINTS "${a2c_agent_DIR}/../../../bin" NO_DEFAULT_PATH REQUIRED)
  find_program(BASELINE_POLICY_EXE baseline_policy HINTS "${follow_policies_DIR}/../../../bin" NO_DEFAULT_PATH REQUIRED)
  add_test(NAME policy_nodes_link_no_simulator
    COMMAND ${CMAKE_COMMAND} "-DEXECUTABLES=${A2C_AGENT_EXE};${BASELINE_POLICY_EXE};${FOLLOW_DEPLOY_EXE}"
            "-DFORBIDDEN=libBullet;libLinearMath;libOSMesa" -P "${CMAKE_CURRENT_SOURCE_DIR}/policies/check_no_link.cmake")
endif()
