# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_contractor_unit SOURCES test_contractors.cpp test_contractor_samples.cpp LIBS boundloc::core)
