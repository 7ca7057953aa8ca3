# SPDX-License-Identifier: Apache-2.0
# The bundled flight end to end (host only).
if(NOT CMAKE_CROSSCOMPILING AND TARGET boundloc_flight)
  boundloc_add_gtest(test_flight_integration SOURCES test_flight.cpp
    LIBS boundloc_flight LABELS "integration;host-only" TIMEOUT 300)
  # The team replay: one node per UAV, the truth inside every epoch the labels put within q.
  boundloc_add_gtest(test_team_integration SOURCES test_team.cpp
    LIBS boundloc_flight LABELS "integration;host-only" TIMEOUT 120)
endif()
