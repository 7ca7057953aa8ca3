# SPDX-License-Identifier: Apache-2.0
# Recorded-stream replay through pseudo-terminals: library boundloc_replay (reusable),
# thin executables boundloc-replay and boundloc-synth-recording.
if(NOT TARGET boundloc_sim_common OR NOT TARGET boundloc_platform OR NOT TARGET boundloc_mcap)
  message(STATUS "boundloc: replay skipped (needs boundloc_sim_common, boundloc_platform, boundloc_mcap)")
  return()
endif()
add_library(boundloc_replay STATIC recording_check.cpp replay.cpp replay_pipeline.cpp synth.cpp)
target_include_directories(boundloc_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(boundloc_replay PUBLIC boundloc_mcap boundloc::platform boundloc_sim_common PRIVATE boundloc_flags)
add_executable(boundloc-replay replay_main.cpp)
target_link_libraries(boundloc-replay PRIVATE boundloc_replay boundloc_cli boundloc_flags)
add_executable(boundloc-synth-recording synth_main.cpp)
target_link_libraries(boundloc-synth-recording PRIVATE boundloc_replay boundloc_cli boundloc_flags)
