# SPDX-License-Identifier: Apache-2.0
# cmake -DOBJDUMP=... -DPROBE=... -P check_storage_sections.cmake: the static Problem,
# Result and SolverWorkspace<2> of storage_probe are in .bss, and the control (constant,
# non-zero storage) is in .data, each at least MIN_BYTES large (so the symbol found is
# the object and the check can fail).
execute_process(COMMAND ${OBJDUMP} -t ${PROBE} OUTPUT_VARIABLE table RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${OBJDUMP} -t ${PROBE} failed (${rc})")
endif()
set(MIN_BYTES 8000)
foreach(pair problem:.bss result:.bss workspace:.bss control:.data)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 what)
  list(GET pair 1 want)
  if(NOT table MATCHES "[ \t](\\.[a-z.]+)[ \t]+([0-9a-f]+)[ \t]+boundloc_probe_${what}\n")
    message(FATAL_ERROR "no symbol boundloc_probe_${what} in ${PROBE}")
  endif()
  set(section ${CMAKE_MATCH_1})
  math(EXPR bytes "0x${CMAKE_MATCH_2}")
  message(STATUS "boundloc_probe_${what}: ${section}, ${bytes} bytes")
  if(NOT section STREQUAL want)
    message(FATAL_ERROR "boundloc_probe_${what} is in ${section}, expected ${want}")
  endif()
  if(bytes LESS MIN_BYTES)
    message(FATAL_ERROR "boundloc_probe_${what} has ${bytes} bytes, expected at least ${MIN_BYTES}")
  endif()
endforeach()
