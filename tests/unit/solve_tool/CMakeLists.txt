# SPDX-License-Identifier: Apache-2.0
# Host-only: the JSON tool is not part of the cross build.
if(CMAKE_CROSSCOMPILING OR NOT TARGET boundloc-solve OR NOT TARGET boundloc_sim_common)
  return()
endif()
boundloc_add_gtest(test_solve_tool SOURCES test_solve_tool.cpp test_solve_mutations.cpp LIBS boundloc_sim_common LABELS host-only)
target_compile_definitions(test_solve_tool PRIVATE BOUNDLOC_SOLVE_EXE="$<TARGET_FILE:boundloc-solve>")
add_dependencies(test_solve_tool boundloc-solve)
# GCC 12 false positive in std::string concatenation (PR 105329).
target_compile_options(test_solve_tool PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
