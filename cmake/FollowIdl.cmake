# Code generation from the ROS-style IDL tree (<pkg>/msg/<Name>.idl under one root).
include_guard(GLOBAL)
include(GNUInstallDirs)

# Splits "pkg/msg/Name.idl" into pkg and Name, rejecting any other layout.
function(_follow_idl_parts file out_pkg out_name)
  if(NOT file MATCHES "^([a-z][a-z0-9_]*)/msg/([A-Z][A-Za-z0-9]*)\\.idl$")
    message(FATAL_ERROR "IDL file '${file}' is not laid out as <pkg>/msg/<Name>.idl")
  endif()
  set(${out_pkg} ${CMAKE_MATCH_1} PARENT_SCOPE)
  set(${out_name} ${CMAKE_MATCH_2} PARENT_SCOPE)
endfunction()

# follow_generate_fastdds(TARGET name IDL_ROOT dir FILES pkg/msg/Name.idl ... [NO_EXPORT])
# Runs fastddsgen -cs -typeros2 (case-sensitive IDL as ROS writes it, no type objects) once per ROS package, keeps only that
# package's own files (fastddsgen also writes code for every included IDL), and builds
# them into one shared library whose headers include as "<pkg>/msg/<Name>PubSubTypes.h".
function(follow_generate_fastdds)
  cmake_parse_arguments(ARG "NO_EXPORT" "TARGET;IDL_ROOT" "FILES" ${ARGN})
  find_program(FASTDDSGEN fastddsgen REQUIRED)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  set(gen_root "${CMAKE_CURRENT_BINARY_DIR}/idl_gen/${ARG_TARGET}")
  set(stage_root "${CMAKE_CURRENT_BINARY_DIR}/idl_stage/${ARG_TARGET}")
  set(all_idl "")
  set(pkgs "")
  foreach(file IN LISTS ARG_FILES)
    _follow_idl_parts(${file} pkg name)
    list(APPEND all_idl "${ARG_IDL_ROOT}/${file}")
    list(APPEND pkgs ${pkg})
    list(APPEND names_${pkg} ${name})
    list(APPEND files_${pkg} ${file})
  endforeach()
  list(REMOVE_DUPLICATES pkgs)
  set(sources "")
  foreach(pkg IN LISTS pkgs)
    set(outputs "")
    set(copies "")
    foreach(name IN LISTS names_${pkg})
      foreach(suffix .h .cxx PubSubTypes.h PubSubTypes.cxx)
        list(APPEND outputs "${gen_root}/${pkg}/msg/${name}${suffix}")
        list(APPEND copies "${stage_root}/${pkg}/${name}${suffix}")
      endforeach()
      list(APPEND sources "${gen_root}/${pkg}/msg/${name}.cxx" "${gen_root}/${pkg}/msg/${name}PubSubTypes.cxx")
    endforeach()
    add_custom_command(OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory "${stage_root}/${pkg}" "${gen_root}/${pkg}/msg"
      COMMAND ${FASTDDSGEN} -cs -typeros2 -replace -I . -d "${stage_root}/${pkg}" ${files_${pkg}}
      # A plain copy: outputs newer than their IDL, so nothing regenerates until an IDL changes.
      COMMAND ${CMAKE_COMMAND} -E copy ${copies} "${gen_root}/${pkg}/msg/"
      DEPENDS ${all_idl}
      WORKING_DIRECTORY "${ARG_IDL_ROOT}"
      COMMENT "fastddsgen: ${pkg} (${names_${pkg}})"
      VERBATIM)
  endforeach()
  add_library(${ARG_TARGET} SHARED ${sources})
  add_library(${PROJECT_NAME}::${ARG_TARGET} ALIAS ${ARG_TARGET})
  target_compile_options(${ARG_TARGET} PRIVATE -w)  # generated code: not ours to warn about
  target_include_directories(${ARG_TARGET} PUBLIC
    "$<BUILD_INTERFACE:${gen_root}>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/${ARG_TARGET}>")
  target_link_libraries(${ARG_TARGET} PUBLIC fastcdr fastrtps)
  if(ARG_NO_EXPORT)  # private types of a package's own executables
    install(TARGETS ${ARG_TARGET} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    return()
  endif()
  install(TARGETS ${ARG_TARGET} EXPORT ${PROJECT_NAME}Targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY "${gen_root}/" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${ARG_TARGET}
    FILES_MATCHING PATTERN "*.h")
  set_property(GLOBAL APPEND PROPERTY FOLLOW_EXPORTED_TARGETS ${ARG_TARGET})
endfunction()

# follow_generate_cyclone(TARGET name IDL_ROOT dir FILES pkg/msg/Name.idl ...)
# Compiles the same IDL tree for Cyclone DDS (C, case-sensitive as ROS writes IDL, final
# extensibility, no type information),
# as an interoperability peer; descriptors are named <pkg>_msg_<Name>_desc.
function(follow_generate_cyclone)
  cmake_parse_arguments(ARG "" "TARGET;IDL_ROOT" "FILES" ${ARGN})
  find_package(CycloneDDS REQUIRED)
  find_program(IDLC idlc REQUIRED)
  set(gen_root "${CMAKE_CURRENT_BINARY_DIR}/idl_gen/${ARG_TARGET}")
  set(sources "")
  set(all_idl "")
  foreach(file IN LISTS ARG_FILES)
    list(APPEND all_idl "${ARG_IDL_ROOT}/${file}")
  endforeach()
  foreach(file IN LISTS ARG_FILES)
    _follow_idl_parts(${file} pkg name)
    set(out "${gen_root}/${pkg}/msg/${name}")
    add_custom_command(OUTPUT "${out}.c" "${out}.h"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${gen_root}"
      COMMAND ${IDLC} -f case-sensitive -x final -t -I "${ARG_IDL_ROOT}" -b "${ARG_IDL_ROOT}" -o "${gen_root}" "${ARG_IDL_ROOT}/${file}"
      DEPENDS ${all_idl}
      COMMENT "idlc: ${file}"
      VERBATIM)
    list(APPEND sources "${out}.c")
  endforeach()
  add_library(${ARG_TARGET} STATIC ${sources})
  target_compile_options(${ARG_TARGET} PRIVATE -w)
  target_include_directories(${ARG_TARGET} PUBLIC "${gen_root}")
  target_link_libraries(${ARG_TARGET} PUBLIC CycloneDDS::ddsc)
endfunction()
