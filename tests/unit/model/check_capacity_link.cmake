# SPDX-License-Identifier: Apache-2.0
# cmake -DCXX=... -DSRC=... -DLIB=... -DINCLUDES="a|b" [-DFLAGS=...] -DOTHER=... -DWORK=... -P check_capacity_link.cmake:
# capacity_probe.cpp links with the library when compiled with the library's own
# headers, and fails to link, naming the capacities, when compiled with a
# capacities_config.hpp of other values (OTHER, first on the include path).
set(common -std=c++20 ${FLAGS} ${SRC} -o)
set(incs)
string(REPLACE "|" ";" INCLUDES "${INCLUDES}")
foreach(d IN LISTS INCLUDES)
  list(APPEND incs -I${d})
endforeach()
execute_process(COMMAND ${CXX} ${common} ${WORK}/same ${incs} ${LIB} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the probe did not link with the library's own headers:\n${err}")
endif()
execute_process(COMMAND ${CXX} ${common} ${WORK}/other -I${OTHER} ${incs} ${LIB} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "the probe linked with headers of other capacities (${OTHER})")
endif()
if(NOT err MATCHES "undefined reference to[^\n]*boundloc::detail::capacities_robots_3_")
  message(FATAL_ERROR "the link failed, but not on the capacities:\n${err}")
endif()
string(REGEX MATCH "undefined reference to[^\n]*" line "${err}")
message(STATUS "mismatch refused: ${line}")
