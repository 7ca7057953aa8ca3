# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_model_unit SOURCES test_problem.cpp test_problem_check.cpp test_interval_angle.cpp test_static_vector.cpp
  LIBS boundloc::core boundloc_test_alloc)

# Static Problem, Result and SolverWorkspace<N> are zero-filled storage (.bss), not images
# of their defaults in .data: objdump on a probe (with a .data control), and the probe run.
add_executable(storage_probe storage_probe.cpp)
target_link_libraries(storage_probe PRIVATE boundloc::core boundloc_flags)
add_test(NAME Storage.DefaultsHeldAtStartUp COMMAND storage_probe)
if(CMAKE_OBJDUMP)
  add_test(NAME Storage.StaticInstancesInBss COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP}
    -DPROBE=$<TARGET_FILE:storage_probe> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_storage_sections.cmake)
endif()

# A program compiled with the headers of other capacities does not link with this library.
function(boundloc_capacity_link_test)
  set(BOUNDLOC_MAX_ROBOTS 3)
  set(BOUNDLOC_CAPACITY_TAG "robots_3_landmarks_${BOUNDLOC_MAX_LANDMARKS}_observations_${BOUNDLOC_MAX_OBSERVATIONS_PER_ROBOT}")
  string(APPEND BOUNDLOC_CAPACITY_TAG "_stack_${BOUNDLOC_STACK_CAPACITY}_subpaving_${BOUNDLOC_MAX_SUBPAVING_BOXES}")
  set(other ${CMAKE_CURRENT_BINARY_DIR}/other_capacities)
  configure_file(${PROJECT_SOURCE_DIR}/toolchain/cmake/capacities_config.hpp.in
    ${other}/boundloc/capacities_config.hpp @ONLY)
  get_target_property(eigen Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(incs ${PROJECT_SOURCE_DIR}/include ${boundloc_BINARY_DIR}/generated/include ${eigen})
  string(REPLACE ";" "|" incs "${incs}")
  set(flags "")
  if(BOUNDLOC_SANITIZE)  # the library is instrumented: so is the probe
    set(flags "-fsanitize=address,undefined")
  endif()
  add_test(NAME Capacities.OtherHeadersFailToLink COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
    -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/capacity_probe.cpp -DLIB=$<TARGET_FILE:boundloc_core> "-DINCLUDES=${incs}"
    "-DFLAGS=${flags}" -DOTHER=${other} -DWORK=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_capacity_link.cmake)
endfunction()
if(NOT BOUNDLOC_MAX_ROBOTS EQUAL 3)
  boundloc_capacity_link_test()
endif()

# A capacity option outside its range stops the configuration with a message naming it.
if(NOT CMAKE_CROSSCOMPILING)
  foreach(bad BOUNDLOC_MAX_ROBOTS=0 BOUNDLOC_STACK_CAPACITY=1x)
    string(REGEX REPLACE "=.*" "" opt ${bad})
    add_test(NAME Capacities.Refused.${opt} COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}
      -B ${CMAKE_CURRENT_BINARY_DIR}/bad_capacity_${opt} -G ${CMAKE_GENERATOR} -D${bad} -DBOUNDLOC_BUILD_TESTS=OFF
      -DBOUNDLOC_BUILD_SIM=OFF -DBOUNDLOC_BUILD_PLATFORM=OFF -DBOUNDLOC_INSTALL=OFF)
    set_tests_properties(Capacities.Refused.${opt} PROPERTIES LABELS "host-only"
      PASS_REGULAR_EXPRESSION "boundloc: ${bad} is not an integer in [0-9]+\\.\\.[0-9]+")
  endforeach()
endif()
