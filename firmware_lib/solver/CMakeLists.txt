# SPDX-License-Identifier: Apache-2.0
target_sources(boundloc_core PRIVATE solver.cpp decoupled_search.cpp joint_search.cpp)
