cmake_minimum_required(VERSION 3.22)
project(follow_dds CXX)
find_package(follow_cmake REQUIRED)
find_package(fastrtps REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(follow_interfaces REQUIRED)
include(CTest)

follow_add_library(follow_dds
  SOURCES src/names.cpp src/domain.cpp src/qos.cpp src/participant.cpp src/waiter.cpp src/process.cpp src/graph_info.cpp src/security.cpp src/shm.cpp
  PUBLIC_DEPS fastrtps
  PRIVATE_DEPS OpenSSL::Crypto)

follow_generate_fastdds(TARGET follow_bench_types NO_EXPORT
  IDL_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/bench/idl"
  FILES follow_bench/msg/Probe.idl)
follow_add_executable(follow_dds_bench
  SOURCES bench/dds_bench.cpp
  DEPS follow_dds follow_bench_types follow_interfaces::follow_interfaces)

follow_add_gtest(test_names SOURCES test/test_names.cpp DEPS follow_dds)
follow_add_gtest(test_domain_qos SOURCES test/test_domain_qos.cpp DEPS follow_dds)
follow_add_gtest(test_security SOURCES test/test_security.cpp
  DEPS follow_dds follow_interfaces::follow_interfaces TIMEOUT 120)
follow_add_gtest(test_graph_info SOURCES test/test_graph_info.cpp
  DEPS follow_dds follow_interfaces::follow_interfaces)
follow_add_gtest(test_shm SOURCES test/test_shm.cpp
  DEPS follow_dds follow_interfaces::follow_interfaces)
follow_add_gtest(test_pubsub SOURCES test/test_pubsub.cpp
  DEPS follow_dds follow_interfaces::follow_interfaces TIMEOUT 120)


follow_export_package(DEPENDENCIES fastrtps)
