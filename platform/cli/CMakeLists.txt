# SPDX-License-Identifier: Apache-2.0
# boundloc_cli: the command-line conventions of the executables (boundloc-node and the
# host tools in sim_host/), header-only on CLI11 (libcli11-dev). Not installed.
if(TARGET boundloc_cli)
  return()
endif()
find_package(CLI11 2 QUIET CONFIG)
if(NOT CLI11_FOUND)
  message(STATUS "boundloc: CLI11 (libcli11-dev) missing, the command-line tools are skipped")
  return()
endif()
add_library(boundloc_cli INTERFACE)
target_include_directories(boundloc_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(boundloc_cli INTERFACE CLI11::CLI11)
# The executables' mains are argument parsing, not hot code: -O1 there (CLI11 is
# header-only, and at -O3 each main took 15-26 s to compile, about 1/4 of the tools' build).
target_compile_options(boundloc_cli INTERFACE $<$<CONFIG:Release>:-O1>)
