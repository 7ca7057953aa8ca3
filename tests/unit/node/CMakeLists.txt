# SPDX-License-Identifier: Apache-2.0
# The node's configuration reader (platform/node/config.cpp).
if(TARGET boundloc_node)
  boundloc_add_gtest(test_node_config SOURCES test_config.cpp LIBS boundloc_node TIMEOUT 60)
endif()
