# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_pipeline SOURCES test_attitude_rate.cpp test_clock_offset.cpp test_epoch_assembler.cpp test_epoch_assembler_yaw.cpp test_epoch_timing.cpp test_image_rate.cpp test_shared_domain.cpp LIBS boundloc::core boundloc_test_alloc LABELS pipeline TIMEOUT 60)
# boundloc-node's image rate configuration (needs the node library; host only).
if(TARGET boundloc_node AND NOT CMAKE_CROSSCOMPILING)
  boundloc_add_gtest(test_pipeline_node SOURCES test_node_image_rate.cpp LIBS boundloc_node LABELS pipeline TIMEOUT 60)
endif()
