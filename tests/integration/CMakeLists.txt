# SPDX-License-Identifier: Apache-2.0
# Recordings replayed through real pseudo-terminals into the drivers (host only).
if(NOT CMAKE_CROSSCOMPILING AND TARGET boundloc_replay)
  boundloc_add_gtest(test_replay_integration SOURCES test_replay.cpp test_mcap.cpp test_recording_rules.cpp
    LIBS boundloc_replay LABELS "integration;host-only" TIMEOUT 120)
  # The recording rules are checked through the tool (its exit status and stderr).
  target_compile_definitions(test_replay_integration PRIVATE BOUNDLOC_REPLAY_EXE="$<TARGET_FILE:boundloc-replay>")
  add_dependencies(test_replay_integration boundloc-replay)
endif()
# Subfolders with their own CMakeLists.txt (sim/: the simulation campaign end to end, issue 4).
# Subfolders, listed (tests/rules/check_cmake_folders.py fails on one left out).
add_subdirectory(camera)
add_subdirectory(flight)
add_subdirectory(node)
add_subdirectory(sim)
add_subdirectory(team)
add_subdirectory(tools)
# Two robots with different clocks exchanging cooperative messages through a pty (host only).
if(NOT CMAKE_CROSSCOMPILING AND TARGET boundloc_platform)
  boundloc_add_gtest(test_coop_clock_integration SOURCES test_coop_clock.cpp
    LIBS boundloc::platform boundloc::core LABELS "integration;host-only" TIMEOUT 60)
endif()
# Unsigned, forged and replayed frames injected through ptys into a keyed node (host only).
if(NOT CMAKE_CROSSCOMPILING AND TARGET boundloc_node)
  boundloc_add_gtest(test_link_auth_integration SOURCES test_link_auth.cpp
    LIBS boundloc_node boundloc::platform LABELS "integration;host-only" TIMEOUT 60)
endif()
