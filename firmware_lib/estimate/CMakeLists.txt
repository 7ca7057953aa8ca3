# SPDX-License-Identifier: Apache-2.0
target_sources(boundloc_core PRIVATE estimate.cpp integrity.cpp)
