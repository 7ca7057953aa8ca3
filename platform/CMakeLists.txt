# SPDX-License-Identifier: Apache-2.0
# boundloc::platform: Linux HAL implementations (clock, serial, camera) and the onboard node.
add_library(boundloc_platform ${BOUNDLOC_LIBRARY_TYPE} clock/posix_clock.cpp)
add_library(boundloc::platform ALIAS boundloc_platform)
set_target_properties(boundloc_platform PROPERTIES EXPORT_NAME platform)
target_include_directories(boundloc_platform PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(boundloc_platform PUBLIC boundloc::core PRIVATE $<BUILD_INTERFACE:boundloc_flags>)

# Each folder with a CMakeLists.txt is an area; it adds its sources with
# target_sources(boundloc_platform PRIVATE ...) or defines its executables.
# Subfolders, listed (tests/rules/check_cmake_folders.py fails on one left out).
add_subdirectory(camera)
add_subdirectory(cli)
add_subdirectory(config)
add_subdirectory(node)
add_subdirectory(serial)
