# SPDX-License-Identifier: Apache-2.0
# boundloc_render: synthetic AprilTag frames with exact truth (needs OpenCV and AprilTag).
if(NOT TARGET boundloc_camera OR NOT BOUNDLOC_APRILTAG_TARGET)
  message(STATUS "boundloc: camera libraries missing, boundloc_render skipped")
  return()
endif()
add_library(boundloc_render STATIC frame_renderer.cpp camera_eval.cpp)
target_include_directories(boundloc_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(boundloc_render PUBLIC boundloc::core boundloc_camera opencv_core opencv_imgproc
  PRIVATE ${BOUNDLOC_APRILTAG_TARGET} boundloc_flags)

add_executable(boundloc-camera-eval camera_eval_main.cpp)
target_link_libraries(boundloc-camera-eval PRIVATE boundloc_render boundloc_arena boundloc_cli boundloc_flags)
target_compile_definitions(boundloc-camera-eval PRIVATE
  BOUNDLOC_DEFAULT_ARENA_DIR="${BOUNDLOC_SHARED_DIR}/data/miluv-config")

# boundloc-corner-accuracy: the detector's corner error on an integrator's images (needs imgcodecs).
if(TARGET opencv_imgcodecs)
  add_library(boundloc_corner_accuracy STATIC corner_accuracy.cpp)
  target_include_directories(boundloc_corner_accuracy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(boundloc_corner_accuracy PUBLIC boundloc_camera opencv_core PRIVATE boundloc_flags)
  add_executable(boundloc-corner-accuracy corner_accuracy_main.cpp)
  target_link_libraries(boundloc-corner-accuracy PRIVATE boundloc_corner_accuracy opencv_imgcodecs boundloc_cli
    boundloc_flags)
endif()
