# SPDX-License-Identifier: Apache-2.0
# Camera path on real photographs, rendered frames and bad inputs (host only:
# needs OpenCV imgcodecs/videoio/calib3d, AprilTag and the renderer).
if(CMAKE_CROSSCOMPILING OR NOT TARGET boundloc_camera OR NOT TARGET boundloc_render OR NOT TARGET boundloc_arena
   OR NOT TARGET opencv_imgcodecs OR NOT TARGET opencv_videoio OR NOT TARGET opencv_calib3d)
  return()
endif()
boundloc_add_gtest(test_camera_integration
  SOURCES test_real_photos.cpp test_rendered.cpp test_bad_inputs.cpp test_calibration_text.cpp test_sources.cpp test_arena.cpp
          test_data_frames.cpp test_roi_detector.cpp
  LIBS boundloc_camera boundloc_render boundloc_arena opencv_imgcodecs opencv_videoio opencv_calib3d
       ${BOUNDLOC_APRILTAG_TARGET}
  LABELS host-only TIMEOUT 300)

if(TARGET boundloc-corner-accuracy)
  boundloc_add_gtest(test_corner_accuracy SOURCES test_corner_accuracy.cpp LIBS boundloc_corner_accuracy
    LABELS host-only TIMEOUT 120)
  target_compile_definitions(test_corner_accuracy PRIVATE
    BOUNDLOC_CORNER_ACCURACY_EXE="$<TARGET_FILE:boundloc-corner-accuracy>")
  add_dependencies(test_corner_accuracy boundloc-corner-accuracy)
endif()
