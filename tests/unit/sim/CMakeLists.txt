# SPDX-License-Identifier: Apache-2.0
# Simulator unit tests (host only: the simulator is not cross-built).
if(TARGET boundloc_sim AND NOT CMAKE_CROSSCOMPILING)
  boundloc_add_gtest(test_sim SOURCES test_scenario.cpp test_markdown.cpp test_campaign.cpp test_figures.cpp
    LIBS boundloc_sim LABELS host-only TIMEOUT 120)
endif()
