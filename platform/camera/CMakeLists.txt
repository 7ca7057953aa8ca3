# SPDX-License-Identifier: Apache-2.0
# boundloc::camera: AprilTag detection on OpenCV images, calibration and landmark
# files, frame sources. A separate target (not linked into boundloc_platform, so
# the SDK export and the ARM64 build are unaffected when OpenCV or AprilTag are
# absent). Needs OpenCV core + imgproc and AprilTag; imgcodecs (PNG/JPEG frames)
# and videoio (V4L2, video files) are used when present.
set(_apriltag_target "")
if(NOT CMAKE_CROSSCOMPILING)
  find_package(OpenCV QUIET COMPONENTS core imgproc)
  find_package(apriltag QUIET)
  if(TARGET apriltag::apriltag)
    set(_apriltag_target apriltag::apriltag)
  endif()
endif()
if(NOT OpenCV_FOUND)
  # Debian's OpenCV CMake files come with libopencv-dev, which cannot be
  # co-installed for a second architecture (imgcodecs pulls in libgdal, not
  # Multi-Arch) and which the main job does not install (it pulls in all 19
  # modules: toolchain/install-deps.sh --main). libopencv-{core,imgproc}-dev
  # (and imgcodecs-dev, when present) give the libraries and headers: import
  # those modules directly.
  find_library(BOUNDLOC_OPENCV_CORE_LIBRARY NAMES opencv_core
    PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH)
  find_library(BOUNDLOC_OPENCV_IMGPROC_LIBRARY NAMES opencv_imgproc
    PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH)
  find_path(BOUNDLOC_OPENCV_CVCONFIG_DIR opencv2/cvconfig.h
    PATHS /usr/include/${CMAKE_LIBRARY_ARCHITECTURE}/opencv4 NO_DEFAULT_PATH)
  find_path(BOUNDLOC_OPENCV_INCLUDE_DIR opencv2/core.hpp PATHS /usr/include/opencv4 NO_DEFAULT_PATH)
  if(BOUNDLOC_OPENCV_CORE_LIBRARY AND BOUNDLOC_OPENCV_IMGPROC_LIBRARY AND BOUNDLOC_OPENCV_CVCONFIG_DIR
     AND BOUNDLOC_OPENCV_INCLUDE_DIR AND NOT TARGET opencv_core)
    add_library(opencv_core SHARED IMPORTED)
    set_target_properties(opencv_core PROPERTIES IMPORTED_LOCATION ${BOUNDLOC_OPENCV_CORE_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES "${BOUNDLOC_OPENCV_CVCONFIG_DIR};${BOUNDLOC_OPENCV_INCLUDE_DIR}")
    add_library(opencv_imgproc SHARED IMPORTED)
    set_target_properties(opencv_imgproc PROPERTIES IMPORTED_LOCATION ${BOUNDLOC_OPENCV_IMGPROC_LIBRARY}
      INTERFACE_LINK_LIBRARIES opencv_core)
    set(OpenCV_FOUND TRUE)
    find_library(BOUNDLOC_OPENCV_IMGCODECS_LIBRARY NAMES opencv_imgcodecs
      PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH)
    if(BOUNDLOC_OPENCV_IMGCODECS_LIBRARY AND NOT TARGET opencv_imgcodecs)
      add_library(opencv_imgcodecs SHARED IMPORTED)
      set_target_properties(opencv_imgcodecs PROPERTIES IMPORTED_LOCATION ${BOUNDLOC_OPENCV_IMGCODECS_LIBRARY}
        INTERFACE_LINK_LIBRARIES opencv_core)
    endif()
  endif()
endif()
if(CMAKE_CROSSCOMPILING)
  # Debian's apriltag CMake files live in /usr/share and name the host's
  # library: on a cross build look for the target's runtime library directly.
  find_library(BOUNDLOC_APRILTAG_LIBRARY NAMES apriltag libapriltag.so.3
    PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH)
  find_path(BOUNDLOC_APRILTAG_INCLUDE_DIR apriltag/apriltag.h)
  if(BOUNDLOC_APRILTAG_LIBRARY AND BOUNDLOC_APRILTAG_INCLUDE_DIR)
    add_library(boundloc_apriltag_imported UNKNOWN IMPORTED)
    set_target_properties(boundloc_apriltag_imported PROPERTIES IMPORTED_LOCATION ${BOUNDLOC_APRILTAG_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${BOUNDLOC_APRILTAG_INCLUDE_DIR})
    set(_apriltag_target boundloc_apriltag_imported)
  endif()
endif()

if(NOT OpenCV_FOUND OR NOT TARGET opencv_core OR NOT TARGET opencv_imgproc OR NOT _apriltag_target)
  message(STATUS "boundloc camera: OpenCV (core, imgproc) or AprilTag not found, boundloc::camera not built")
  return()
endif()

# Visible to sim_host/ and tests/ (imported targets are directory-scoped otherwise).
foreach(t opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d ${_apriltag_target})
  if(TARGET ${t})
    get_target_property(_global ${t} IMPORTED_GLOBAL)
    if(NOT _global)
      set_target_properties(${t} PROPERTIES IMPORTED_GLOBAL TRUE)
    endif()
  endif()
endforeach()

add_library(boundloc_camera STATIC tag_detector.cpp camera_files.cpp calibration_text.cpp landmark_observer.cpp frame_source.cpp
  roi_detector.cpp)
add_library(boundloc::camera ALIAS boundloc_camera)
target_link_libraries(boundloc_camera PUBLIC boundloc::platform opencv_core opencv_imgproc
  PRIVATE ${_apriltag_target} $<BUILD_INTERFACE:boundloc_flags>)
set(_have_imgcodecs 0)
set(_have_videoio 0)
if(TARGET opencv_imgcodecs)
  set(_have_imgcodecs 1)
  target_link_libraries(boundloc_camera PUBLIC opencv_imgcodecs)
endif()
if(TARGET opencv_videoio)
  set(_have_videoio 1)
  target_link_libraries(boundloc_camera PUBLIC opencv_videoio)
endif()
target_compile_definitions(boundloc_camera PRIVATE BOUNDLOC_CAMERA_HAVE_IMGCODECS=${_have_imgcodecs}
  BOUNDLOC_CAMERA_HAVE_VIDEOIO=${_have_videoio})
# The library's headers are C; the raw AprilTag target is also offered to the
# renderer and tests (tag bitmaps from the family codes).
set(BOUNDLOC_APRILTAG_TARGET ${_apriltag_target} CACHE INTERNAL "AprilTag library target")
