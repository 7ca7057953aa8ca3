# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_solver_property SOURCES test_solver_property.cpp test_outlier_property.cpp test_anytime_property.cpp
  test_shared_domain_property.cpp
  LIBS boundloc::core boundloc_test_alloc LABELS property TIMEOUT 900)
