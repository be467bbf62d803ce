cmake_minimum_required(VERSION 3.22)
project(follow_description NONE)
install(DIRECTORY urdf DESTINATION share/${PROJECT_NAME})
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/follow_descriptionConfig.cmake"
  "get_filename_component(FOLLOW_DESCRIPTION_DIR \"\${CMAKE_CURRENT_LIST_DIR}/..\" ABSOLUTE)\n")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/follow_descriptionConfig.cmake" DESTINATION share/${PROJECT_NAME}/cmake)
