# SPDX-License-Identifier: Apache-2.0
# The layering rules of DESIGN.md, checked on the tree (and on a tree that breaks
# each rule, so the check itself is known to fail when it should).
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layering.Tree
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME Layering.CatchesViolations
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_check_layering.py
          ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py)
set_tests_properties(Layering.Tree Layering.CatchesViolations PROPERTIES LABELS "host-only")
# Subfolders are listed, not globbed, and none is left out.
add_test(NAME CMakeFolders.Tree
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_cmake_folders.py ${PROJECT_SOURCE_DIR})
add_test(NAME CMakeFolders.CatchesOmissions
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_check_cmake_folders.py
          ${CMAKE_CURRENT_SOURCE_DIR}/check_cmake_folders.py)
set_tests_properties(CMakeFolders.Tree CMakeFolders.CatchesOmissions PROPERTIES LABELS "host-only")
# The C++ layout is .clang-format's (bash toolchain/format.sh rewrites the files).
find_program(BOUNDLOC_CLANG_FORMAT NAMES clang-format-14 clang-format)
add_test(NAME Format.Tree COMMAND bash ${PROJECT_SOURCE_DIR}/toolchain/format.sh --check)
set_tests_properties(Format.Tree PROPERTIES LABELS "host-only")
