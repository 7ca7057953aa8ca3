# SPDX-License-Identifier: Apache-2.0
# The bundled flight: generator (boundloc-flight-gen) and the end-to-end replay
# (library boundloc_flight, boundloc-flight-replay). Needs the camera, render, arena,
# replay and node parts (render/replay are defined after this folder: their own guards
# hold whenever the conditions below do).
if(CMAKE_CROSSCOMPILING OR NOT TARGET boundloc_camera OR NOT BOUNDLOC_APRILTAG_TARGET
   OR NOT TARGET boundloc_sim_common OR NOT TARGET boundloc_node OR NOT TARGET boundloc_arena)
  message(STATUS "boundloc: flight tools skipped (need camera, node, sim_common, arena)")
  return()
endif()
add_library(boundloc_flight STATIC flight_gen.cpp flight_replay.cpp flight_figure.cpp problem_json_bridge.cpp fault_labels.cpp
  team_replay.cpp team_figure.cpp team_nodes.cpp)
target_include_directories(boundloc_flight PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(boundloc_flight PUBLIC boundloc_node boundloc_replay boundloc_render boundloc_arena boundloc_mcap
  boundloc_sim_common PRIVATE boundloc_report boundloc_flags)
add_executable(boundloc-flight-gen gen_main.cpp)
target_link_libraries(boundloc-flight-gen PRIVATE boundloc_flight boundloc_cli boundloc_flags)
target_compile_definitions(boundloc-flight-gen PRIVATE
  BOUNDLOC_DEFAULT_ARENA_DIR="${BOUNDLOC_SHARED_DIR}/data/miluv-config")
add_executable(boundloc-flight-replay replay_main.cpp)
target_link_libraries(boundloc-flight-replay PRIVATE boundloc_flight boundloc_cli boundloc_flags)
add_executable(boundloc-team-replay team_main.cpp)
target_link_libraries(boundloc-team-replay PRIVATE boundloc_flight boundloc_cli boundloc_flags)
if(TARGET boundloc-node)  # the node process it runs per UAV (--node overrides)
  target_compile_definitions(boundloc-team-replay PRIVATE BOUNDLOC_NODE_EXE="$<TARGET_FILE:boundloc-node>")
  add_dependencies(boundloc-team-replay boundloc-node)
endif()
