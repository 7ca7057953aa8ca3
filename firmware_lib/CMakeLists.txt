# SPDX-License-Identifier: Apache-2.0
# boundloc::core: the flight library. Links Eigen only; no exceptions, no RTTI.
add_library(boundloc_core ${BOUNDLOC_LIBRARY_TYPE} core/assert.cpp core/capacities.cpp core/decimal.cpp)
add_library(boundloc::core ALIAS boundloc_core)
set_target_properties(boundloc_core PROPERTIES OUTPUT_NAME boundloc_core EXPORT_NAME core)
target_compile_features(boundloc_core PUBLIC cxx_std_20)
target_include_directories(boundloc_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(boundloc_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:boundloc_flags>)
# Outward rounding relies on IEEE semantics: exported so consumers keep them.
target_compile_options(boundloc_core
  PUBLIC -fno-fast-math -frounding-math -ffp-contract=off
  PRIVATE -fno-exceptions -fno-rtti -Wframe-larger-than=65536)
# Capacities: cache options, the generated capacities_config.hpp and its link check.
include(${PROJECT_SOURCE_DIR}/toolchain/cmake/boundloc_capacities.cmake)
set_source_files_properties(core/capacities.cpp PROPERTIES
  COMPILE_DEFINITIONS BOUNDLOC_CAPACITY_SYMBOL=capacities_${BOUNDLOC_CAPACITY_TAG})

# Each folder with a CMakeLists.txt is an area; it adds its sources with
# target_sources(boundloc_core PRIVATE ...).
# Subfolders, listed (tests/rules/check_cmake_folders.py fails on one left out).
add_subdirectory(camera)
add_subdirectory(codec)
add_subdirectory(contractor)
add_subdirectory(estimate)
add_subdirectory(model)
add_subdirectory(pipeline)
add_subdirectory(solver)
add_subdirectory(tracker)
