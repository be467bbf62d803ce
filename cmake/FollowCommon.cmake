# The one CMake module of the workspace: build defaults, warnings, targets, tests and
# install/export, so that a package's CMakeLists.txt reads as a list of what it builds.
include_guard(GLOBAL)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release by default)" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Installed executables find the workspace's shared libraries without LD_LIBRARY_PATH.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

option(FOLLOW_WARNINGS_AS_ERRORS "Treat compiler warnings as errors in workspace code" OFF)

# Warnings for code we write (never for generated code).
function(follow_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wformat=2)
  if(FOLLOW_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# follow_add_library(name SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [NO_WARNINGS])
# A shared library with headers under include/, exported as ${PROJECT_NAME}::name.
function(follow_add_library name)
  cmake_parse_arguments(ARG "NO_WARNINGS" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} SHARED ${ARG_SOURCES})
  add_library(${PROJECT_NAME}::${name} ALIAS ${name})
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/include")
    target_include_directories(${name} PUBLIC
      "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
      "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  if(NOT ARG_NO_WARNINGS)
    follow_target_warnings(${name})
  endif()
  install(TARGETS ${name} EXPORT ${PROJECT_NAME}Targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set_property(GLOBAL APPEND PROPERTY FOLLOW_EXPORTED_TARGETS ${name})
endfunction()

# follow_add_executable(name SOURCES ... [DEPS ...] [NO_INSTALL])
function(follow_add_executable name)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  follow_target_warnings(${name})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endfunction()

# follow_add_gtest(name SOURCES ... [DEPS ...] [TIMEOUT s] [DEFINITIONS NAME="value" ...])
# One ctest entry per test case; test processes stay on the loopback interface.
function(follow_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;DEFINITIONS" ${ARGN})
  if(NOT BUILD_TESTING)
    return()
  endif()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  follow_target_warnings(${name})
  # Listing a test binary loads its libraries (LibTorch's take seconds on a loaded
  # machine): give the listing the time a test gets, not CMake's 5 s.
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT ${ARG_TIMEOUT}
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} ENVIRONMENT "ROS_LOCALHOST_ONLY=1")
endfunction()

# follow_export_package([DEPENDENCIES pkg ...] [CONFIG_EXTRA cmake-code])
# Installs ${PROJECT_NAME}Config.cmake exporting every library made with follow_add_library,
# re-finding the packages those libraries need.
function(follow_export_package)
  cmake_parse_arguments(ARG "" "CONFIG_EXTRA" "DEPENDENCIES" ${ARGN})
  set(config_dir ${CMAKE_INSTALL_DATADIR}/${PROJECT_NAME}/cmake)
  get_property(targets GLOBAL PROPERTY FOLLOW_EXPORTED_TARGETS)
  if(targets)
    install(EXPORT ${PROJECT_NAME}Targets NAMESPACE ${PROJECT_NAME}:: DESTINATION ${config_dir})
  endif()
  set(body "include(CMakeFindDependencyMacro)\n")
  foreach(dep IN LISTS ARG_DEPENDENCIES)
    string(APPEND body "find_dependency(${dep})\n")
  endforeach()
  if(targets)
    string(APPEND body "include(\"\${CMAKE_CURRENT_LIST_DIR}/${PROJECT_NAME}Targets.cmake\")\n")
  endif()
  string(APPEND body "${ARG_CONFIG_EXTRA}\n")
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}Config.cmake" "${body}")
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}Config.cmake" DESTINATION ${config_dir})
endfunction()
