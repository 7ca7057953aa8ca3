# SPDX-License-Identifier: Apache-2.0
# Google Benchmark programs (host only): each folder below with a CMakeLists.txt is added.
# Subfolders, listed (tests/rules/check_cmake_folders.py fails on one left out); roi_timing
# is a plain program, also cross-built.
add_subdirectory(roi_timing)
if(NOT BOUNDLOC_BUILD_BENCH OR CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "boundloc: Google Benchmark not found, benchmarks skipped")
  return()
endif()
# Subfolders, listed (tests/rules/check_cmake_folders.py fails on one left out).
add_subdirectory(kernel)
add_subdirectory(node)
add_subdirectory(solver)
