# SPDX-License-Identifier: Apache-2.0
# The assembler's configuration keys: one schema for the node's file and the replay's JSON.
target_sources(boundloc_platform PRIVATE assembler_keys.cpp)
