cmake_minimum_required(VERSION 3.22)
project(follow_scenarios NONE)
# Data only: the worlds and scenario files, installed where follow_scenario finds them.
install(DIRECTORY worlds families DESTINATION share/${PROJECT_NAME})
file(GLOB scenario_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.yaml")
install(FILES ${scenario_files} DESTINATION share/${PROJECT_NAME})
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/follow_scenariosConfig.cmake"
  "get_filename_component(FOLLOW_SCENARIOS_DIR \"\${CMAKE_CURRENT_LIST_DIR}/..\" ABSOLUTE)\n")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/follow_scenariosConfig.cmake" DESTINATION share/${PROJECT_NAME}/cmake)
