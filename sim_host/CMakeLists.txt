# SPDX-License-Identifier: Apache-2.0
# Host tools: demo, problem-file solver, simulator, recording and replay.
# Command-line conventions: platform/cli/ (added here too when platform/ is not built).
if(NOT TARGET boundloc_cli)
  add_subdirectory(${PROJECT_SOURCE_DIR}/platform/cli ${CMAKE_CURRENT_BINARY_DIR}/cli)
endif()
if(NOT TARGET boundloc_cli)
  message(FATAL_ERROR "boundloc: the host tools need CLI11 (libcli11-dev, see toolchain/install-deps.sh)")
endif()
add_executable(boundloc-demo demo/demo.cpp)
target_link_libraries(boundloc-demo PRIVATE boundloc::core boundloc_cli boundloc_flags)

# Subfolders, listed (tests/rules/check_cmake_folders.py fails on one left out).
add_subdirectory(arena)
add_subdirectory(common)
add_subdirectory(flight)
add_subdirectory(mcap)
add_subdirectory(record)
add_subdirectory(render)
add_subdirectory(replay)
add_subdirectory(report)
add_subdirectory(sim)
add_subdirectory(solve)
