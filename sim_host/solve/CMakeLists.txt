# SPDX-License-Identifier: Apache-2.0
# boundloc-solve: problem files in, result files out (formats/problem-v1.md).
if(NOT TARGET boundloc_sim_common)
  return()
endif()
add_executable(boundloc-solve solve_main.cpp)
target_link_libraries(boundloc-solve PRIVATE boundloc_sim_common boundloc::platform boundloc_cli boundloc_flags)
