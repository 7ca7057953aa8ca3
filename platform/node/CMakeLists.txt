# SPDX-License-Identifier: Apache-2.0
# boundloc-node: the onboard node (configuration, scene, per-frame pipeline), and its
# library boundloc_node (reused by the host's flight replay). Needs boundloc::camera.
if(NOT TARGET boundloc_camera)
  message(STATUS "boundloc: boundloc::camera missing, boundloc-node skipped")
  return()
endif()
add_library(boundloc_node STATIC config.cpp frame_pipeline.cpp node_runner.cpp)
target_include_directories(boundloc_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(boundloc_node PUBLIC boundloc::core boundloc::platform boundloc_camera Threads::Threads PRIVATE boundloc_flags)
if(NOT TARGET boundloc_cli)
  return()  # platform/cli/ said why
endif()
add_executable(boundloc-node node_main.cpp)
target_link_libraries(boundloc-node PRIVATE boundloc_node boundloc_cli Threads::Threads boundloc_flags)
