# SPDX-License-Identifier: Apache-2.0
# A small onboard application that uses boundloc the way an integrator does, built
# OUTSIDE the main build (tests/CMakeLists.txt skips this folder).
#   Installed package:  cmake -S tests/consumer -B <dir> -DCMAKE_PREFIX_PATH=<prefix>
#   As a subdirectory:  cmake -S tests/consumer -B <dir> -DBOUNDLOC_SOURCE_DIR=<boundloc checkout>
# Any CMAKE_CXX_FLAGS may be given (e.g. "-O3 -ffast-math -march=native"): the
# floating-point options boundloc::core exports come after them and win.
cmake_minimum_required(VERSION 3.22)
project(boundloc_consumer VERSION 1.0 LANGUAGES CXX)
# The consumer picks its own standard (boundloc needs C++20 or later) and strict
# warnings: the public headers must compile clean under them.
set(CONSUMER_CXX_STANDARD 23 CACHE STRING "C++ standard of the consumer")
set(CMAKE_CXX_STANDARD ${CONSUMER_CXX_STANDARD})
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CONSUMER_WARNINGS -Wall -Wextra -Wconversion -Wsign-conversion -Werror)

set(BOUNDLOC_SOURCE_DIR "" CACHE PATH "Build boundloc from this source tree (add_subdirectory) instead of find_package")
option(CONSUMER_WITH_CAMERA "Also build camera_probe against boundloc::camera (needs OpenCV and AprilTag)" OFF)
set(_components core platform)
if(CONSUMER_WITH_CAMERA)
  list(APPEND _components camera)
endif()
if(BOUNDLOC_SOURCE_DIR)
  set(BOUNDLOC_BUILD_BENCH OFF CACHE BOOL "")
  set(BOUNDLOC_INSTALL OFF CACHE BOOL "")
  add_subdirectory(${BOUNDLOC_SOURCE_DIR} boundloc EXCLUDE_FROM_ALL)
else()
  find_package(boundloc 0.1 REQUIRED COMPONENTS ${_components})
endif()

add_executable(boundloc_consumer main.cpp rigour_checks.cpp alloc_count.cpp api_rules.cpp)
target_compile_options(boundloc_consumer PRIVATE ${CONSUMER_WARNINGS})
target_link_libraries(boundloc_consumer PRIVATE boundloc::core boundloc::platform)
if(NOT BOUNDLOC_SOURCE_DIR)  # the headers must be those of the package version found
  target_compile_definitions(boundloc_consumer PRIVATE CONSUMER_PACKAGE_VERSION_MAJOR=${boundloc_VERSION_MAJOR}
    CONSUMER_PACKAGE_VERSION_MINOR=${boundloc_VERSION_MINOR} CONSUMER_PACKAGE_VERSION_PATCH=${boundloc_VERSION_PATCH})
endif()

enable_testing()
add_test(NAME boundloc_consumer COMMAND boundloc_consumer)

if(CONSUMER_WITH_CAMERA)
  add_executable(camera_probe camera_probe.cpp)
  target_compile_options(camera_probe PRIVATE ${CONSUMER_WARNINGS})
  target_link_libraries(camera_probe PRIVATE boundloc::camera)
  add_test(NAME camera_probe COMMAND camera_probe)
endif()
