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
