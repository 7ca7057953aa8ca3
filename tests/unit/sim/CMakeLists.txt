# SPDX-License-Identifier: Apache-2.0
# Simulator unit tests (host only: the simulator is not cross-built).
if(TARGET boundloc_sim AND NOT CMAKE_CROSSCOMPILING)
  boundloc_add_gtest(test_sim SOURCES test_scenario.cpp test_markdown.cpp test_campaign.cpp test_figures.cpp test_shard.cpp
    LIBS boundloc_sim LABELS host-only TIMEOUT 120)
endif()
# The flight replay's figure (sim_host/flight/flight_figure.cpp).
if(TARGET boundloc_flight AND NOT CMAKE_CROSSCOMPILING)
  boundloc_add_gtest(test_flight_figure SOURCES test_flight_figure.cpp LIBS boundloc_flight LABELS host-only TIMEOUT 60)
endif()
