# SPDX-License-Identifier: Apache-2.0
# The storage capacities of boundloc::core as CMake cache options, checked here and
# written into the generated header boundloc/capacities_config.hpp (installed with the
# others; boundloc/capacities.hpp includes it). Included from firmware_lib/CMakeLists.txt.
# The library defines a symbol named after the values and every translation unit that
# includes the headers refers to it, so a program compiled with the headers of one
# build and linked with the library of another fails to link instead of running with
# mismatched layouts.

# boundloc_capacity(NAME DEFAULT MIN MAX DOC): a cache option, an integer in [MIN, MAX].
function(boundloc_capacity name default min max doc)
  set(${name} ${default} CACHE STRING "${doc} (${min}..${max}; default ${default})")
  set(v "${${name}}")
  if(NOT v MATCHES "^[0-9]+$" OR v LESS ${min} OR v GREATER ${max})
    message(FATAL_ERROR "boundloc: ${name}=${v} is not an integer in ${min}..${max} (${doc}; default ${default})")
  endif()
endfunction()
boundloc_capacity(BOUNDLOC_MAX_ROBOTS 8 1 64 "Robots in one Problem")
boundloc_capacity(BOUNDLOC_MAX_LANDMARKS 64 1 4096 "Surveyed landmarks in one Problem (4 per AprilTag)")
boundloc_capacity(BOUNDLOC_MAX_OBSERVATIONS_PER_ROBOT 32 1 4096 "Image points per robot in one Problem")
boundloc_capacity(BOUNDLOC_STACK_CAPACITY 256 2 65536 "Depth of the solver's stack per robot")
boundloc_capacity(BOUNDLOC_MAX_SUBPAVING_BOXES 512 2 65536 "Boxes of the outer subpaving per robot")

set(BOUNDLOC_CAPACITY_TAG "robots_${BOUNDLOC_MAX_ROBOTS}_landmarks_${BOUNDLOC_MAX_LANDMARKS}")
string(APPEND BOUNDLOC_CAPACITY_TAG "_observations_${BOUNDLOC_MAX_OBSERVATIONS_PER_ROBOT}")
string(APPEND BOUNDLOC_CAPACITY_TAG "_stack_${BOUNDLOC_STACK_CAPACITY}_subpaving_${BOUNDLOC_MAX_SUBPAVING_BOXES}")
set(BOUNDLOC_GENERATED_INCLUDE_DIR ${boundloc_BINARY_DIR}/generated/include)
configure_file(${CMAKE_CURRENT_LIST_DIR}/capacities_config.hpp.in
  ${BOUNDLOC_GENERATED_INCLUDE_DIR}/boundloc/capacities_config.hpp @ONLY)
target_include_directories(boundloc_core PUBLIC $<BUILD_INTERFACE:${BOUNDLOC_GENERATED_INCLUDE_DIR}>)
message(STATUS "boundloc: capacities ${BOUNDLOC_CAPACITY_TAG}")
