# SPDX-License-Identifier: Apache-2.0
# Tests: each folder below with a CMakeLists.txt is added. Use boundloc_add_gtest().
if(CMAKE_CROSSCOMPILING)
  # Debian ships GoogleTest sources; build them for the target architecture.
  if(NOT TARGET GTest::gtest_main)
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
    add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/_googletest EXCLUDE_FROM_ALL)
    foreach(t gtest gtest_main gmock gmock_main)
      if(NOT TARGET GTest::${t})
        add_library(GTest::${t} ALIAS ${t})
      endif()
    endforeach()
  endif()
else()
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

# boundloc_add_gtest(NAME SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s])
function(boundloc_add_gtest name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest_main boundloc_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    BOUNDLOC_SHARED_DIR="${BOUNDLOC_SHARED_DIR}"
    BOUNDLOC_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${A_TIMEOUT} LABELS "${A_LABELS}")
endfunction()

boundloc_add_subfolders(PATTERNS "*" "unit/*" EXCEPT consumer)
