# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_estimate_unit SOURCES test_estimate.cpp test_integrity.cpp LIBS boundloc::core boundloc_test_alloc)
