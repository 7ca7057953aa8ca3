# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_tracker SOURCES test_tracker.cpp test_merge_order.cpp LIBS boundloc::core boundloc_test_alloc LABELS tracker TIMEOUT 300)
