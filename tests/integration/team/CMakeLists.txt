# SPDX-License-Identifier: Apache-2.0
# The two-UAV team as one boundloc-node process per UAV, their cooperative links bridged
# through a radio model, fed from the bundled team flight (host only).
if(NOT CMAKE_CROSSCOMPILING AND TARGET boundloc-node AND TARGET boundloc_flight)
  boundloc_add_gtest(test_team_nodes_integration SOURCES test_team_nodes.cpp
    LIBS boundloc_flight boundloc::platform LABELS "integration;host-only" TIMEOUT 120)
  target_compile_definitions(test_team_nodes_integration PRIVATE BOUNDLOC_NODE_EXE="$<TARGET_FILE:boundloc-node>")
  add_dependencies(test_team_nodes_integration boundloc-node)
endif()
