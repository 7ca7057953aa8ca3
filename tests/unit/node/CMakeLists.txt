# SPDX-License-Identifier: Apache-2.0
# The node's configuration reader (platform/node/config.cpp) and the Node on in-memory
# streams (platform/node/node_runner.cpp).
if(TARGET boundloc_node)
  boundloc_add_gtest(test_node_config SOURCES test_config.cpp LIBS boundloc_node TIMEOUT 60)
  boundloc_add_gtest(test_node_runner SOURCES test_node_runner.cpp LIBS boundloc_node boundloc_test_alloc TIMEOUT 60)
endif()
# The assembler's keys read the same way by the node and the replay (sim_host/replay).
if(TARGET boundloc_node AND TARGET boundloc_replay)
  boundloc_add_gtest(test_assembler_keys SOURCES test_assembler_keys.cpp LIBS boundloc_node boundloc_replay TIMEOUT 60)
endif()
