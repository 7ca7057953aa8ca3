# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_solver_unit SOURCES test_solver.cpp test_filter_predicates.cpp LIBS boundloc::core)
