# SPDX-License-Identifier: Apache-2.0
# Property tests: each folder below with a CMakeLists.txt is added.
# Subfolders, listed (tests/rules/check_cmake_folders.py fails on one left out).
add_subdirectory(kernel)
add_subdirectory(solver)
