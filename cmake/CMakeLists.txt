cmake_minimum_required(VERSION 3.22)
project(follow_cmake NONE)

# An installable CMake module, found by every package with find_package(follow_cmake).
include(CMakePackageConfigHelpers)
set(config_dir share/follow_cmake/cmake)
configure_file(follow_cmakeConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/follow_cmakeConfig.cmake" @ONLY)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/follow_cmakeConfigVersion.cmake"
  VERSION 0.1.0 COMPATIBILITY SameMajorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/follow_cmakeConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/follow_cmakeConfigVersion.cmake"
  FollowCommon.cmake
  FollowIdl.cmake
  DESTINATION ${config_dir})
