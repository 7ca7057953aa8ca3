# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_model_unit SOURCES test_problem.cpp test_problem_check.cpp test_interval_angle.cpp LIBS boundloc::core)
