# cmake -DEXECUTABLES="a;b" -DFORBIDDEN="libX;libY" -P check_no_link.cmake
# Fails when any of EXECUTABLES loads a library whose name starts with one of FORBIDDEN,
# directly or through another library (what the dynamic loader would map, as ldd lists it).
foreach(exe IN LISTS EXECUTABLES)
  execute_process(COMMAND ldd "${exe}" OUTPUT_VARIABLE libs RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ldd ${exe} failed (${rc})")
  endif()
  foreach(lib IN LISTS FORBIDDEN)
    string(REGEX MATCH "[ \t]${lib}[^ \t\n]*" hit "${libs}")
    if(hit)
      message(FATAL_ERROR "${exe} loads${hit}: a policy node must not depend on the simulator")
    endif()
  endforeach()
  string(REGEX MATCHALL "\n" lines "${libs}")
  list(LENGTH lines n)
  message(STATUS "${exe}: ${n} libraries, none of ${FORBIDDEN}")
endforeach()
