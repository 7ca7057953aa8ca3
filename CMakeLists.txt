# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.22)
project(boundloc VERSION 0.1.0 DESCRIPTION "Guaranteed cooperative pose domains for UAV teams" LANGUAGES CXX)

set(_top OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_top ON)
endif()
option(BOUNDLOC_BUILD_TESTS "Build unit, property and conformance tests" ${_top})
option(BOUNDLOC_BUILD_SIM "Build the host tools in sim_host/" ${_top})
option(BOUNDLOC_BUILD_PLATFORM "Build the Linux HAL implementations in platform/" ON)
option(BOUNDLOC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BOUNDLOC_WERROR "Treat warnings as errors" OFF)
option(BOUNDLOC_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(BOUNDLOC_INSTALL "Generate install rules" ON)
option(BOUNDLOC_BUILD_SHARED "Build boundloc::core and boundloc::platform as shared libraries" OFF)
set(BOUNDLOC_LIBRARY_TYPE STATIC)
if(BOUNDLOC_BUILD_SHARED)
  set(BOUNDLOC_LIBRARY_TYPE SHARED)
endif()

# Outside data for tests and host tools (real AprilTag photographs, ITF1788 vectors,
# the MILUV arena): the shared/ folder beside the checkout unless told otherwise.
set(BOUNDLOC_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with the shared test data (data/apriltag-test-images, data/itf1788, data/miluv-config)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Build-only flags every project target links privately: warnings, sanitizers.
add_library(boundloc_flags INTERFACE)
target_compile_options(boundloc_flags INTERFACE -Wall -Wextra -Wshadow -Wdouble-promotion
  -Wfloat-conversion $<$<BOOL:${BOUNDLOC_WERROR}>:-Werror>)
if(BOUNDLOC_SANITIZE)
  # vptr checks need RTTI, which the core is built without (-fno-rtti): a class with a
  # virtual function used from RTTI code would otherwise need the core's typeinfo.
  target_compile_options(boundloc_flags INTERFACE -fsanitize=address,undefined -fno-sanitize=vptr
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(boundloc_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(firmware_lib)
if(BOUNDLOC_BUILD_PLATFORM)
  add_subdirectory(platform)
endif()
# Version header, install rules, CMake package and pkg-config files (the SDK).
include(${PROJECT_SOURCE_DIR}/toolchain/cmake/boundloc_package.cmake)
if(BOUNDLOC_BUILD_SIM)
  add_subdirectory(sim_host)
endif()
if(BOUNDLOC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
