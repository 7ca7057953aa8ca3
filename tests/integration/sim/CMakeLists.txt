# SPDX-License-Identifier: Apache-2.0
# A small simulation campaign end to end (all six campaigns on 5 positions, the CLI,
# the export round trip). Host only; a few seconds in Release, under a minute with ASan.
if(TARGET boundloc_sim AND TARGET boundloc-sim AND NOT CMAKE_CROSSCOMPILING)
  boundloc_add_gtest(test_sim_campaign SOURCES test_sim_campaign.cpp test_sim_shard_cli.cpp LIBS boundloc_sim LABELS host-only TIMEOUT 300)
  target_compile_definitions(test_sim_campaign PRIVATE BOUNDLOC_SIM_EXE="$<TARGET_FILE:boundloc-sim>")
  add_dependencies(test_sim_campaign boundloc-sim)
endif()
