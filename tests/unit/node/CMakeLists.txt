# SPDX-License-Identifier: Apache-2.0
# The node's configuration reader (platform/node/config.cpp) and the Node on in-memory
# streams (platform/node/node_runner.cpp).
if(TARGET boundloc_node)
  boundloc_add_gtest(test_node_config SOURCES test_config.cpp LIBS boundloc_node TIMEOUT 60)
  boundloc_add_gtest(test_node_runner SOURCES test_node_runner.cpp LIBS boundloc_node boundloc_test_alloc TIMEOUT 60)
endif()
