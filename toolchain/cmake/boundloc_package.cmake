# SPDX-License-Identifier: Apache-2.0
# The SDK: version header, library type, install rules, CMake package and pkg-config
# files. Included once from the top-level CMakeLists.txt after the library targets
# exist. Layout (GNUInstallDirs): include/boundloc/..., lib[/<multiarch>]/libboundloc_*.a|so,
# lib[/<multiarch>]/cmake/boundloc/, lib[/<multiarch>]/pkgconfig/boundloc*.pc.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Version header, generated from project(VERSION); also used by add_subdirectory consumers.
set(_gen_include ${boundloc_BINARY_DIR}/generated/include)
configure_file(${CMAKE_CURRENT_LIST_DIR}/version.hpp.in ${_gen_include}/boundloc/version.hpp @ONLY)
target_include_directories(boundloc_core PUBLIC $<BUILD_INTERFACE:${_gen_include}>)

set(_boundloc_targets boundloc_core)
if(TARGET boundloc_platform)
  list(APPEND _boundloc_targets boundloc_platform)
endif()

# boundloc::camera (platform/camera, OpenCV + AprilTag) joins the package when it is
# built and links only package targets a consumer can find again: OpenCV's opencv_*
# and apriltag::apriltag. (On the ARM64 cross build AprilTag is a bare library file.)
set(_camera_exported OFF)
set(_camera_opencv "")
set(_camera_apriltag OFF)
if(TARGET boundloc_camera AND TARGET boundloc_platform)
  set(_camera_exported ON)
  get_target_property(_cam_libs boundloc_camera LINK_LIBRARIES)
  foreach(l IN LISTS _cam_libs)
    if(l MATCHES "^opencv_([a-z0-9_]+)$")
      list(APPEND _camera_opencv ${CMAKE_MATCH_1})
    elseif(l STREQUAL "apriltag::apriltag")
      set(_camera_apriltag ON)
    elseif(NOT l MATCHES "^boundloc::(core|platform)$" AND NOT l MATCHES "^\\$<BUILD_INTERFACE:")
      set(_camera_exported OFF)
      message(STATUS "boundloc SDK: boundloc::camera not exported (links ${l})")
    endif()
  endforeach()
  if(_camera_exported)
    set_target_properties(boundloc_camera PROPERTIES EXPORT_NAME camera)
  endif()
endif()
set_target_properties(${_boundloc_targets} PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
if(BOUNDLOC_BUILD_SHARED)
  set_target_properties(${_boundloc_targets} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

if(NOT BOUNDLOC_INSTALL)
  return()
endif()

# A library target linked (even PRIVATE, for a static library) into an exported one
# must be exported too, or CMake's generate step fails for every build. Rather than
# break the tree, skip the install rules with a warning (the SDK stage then fails).
foreach(t IN LISTS _boundloc_targets)
  get_target_property(_libs ${t} LINK_LIBRARIES)
  foreach(l IN LISTS _libs)
    if(l MATCHES "^\\$<" OR NOT TARGET ${l})
      continue()
    endif()
    get_target_property(_imported ${l} IMPORTED)
    get_target_property(_aliased ${l} ALIASED_TARGET)
    if(_aliased)
      set(l ${_aliased})
    endif()
    if(NOT _imported AND NOT l IN_LIST _boundloc_targets)
      message(WARNING "boundloc SDK: ${t} links ${l}, which is not exported; no install rules. "
        "Link it as $<BUILD_INTERFACE:${l}> or export it in toolchain/cmake/boundloc_package.cmake.")
      return()
    endif()
  endforeach()
endforeach()

set(BOUNDLOC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/boundloc CACHE STRING
  "Where the CMake package files of boundloc are installed, relative to the prefix")
set(BOUNDLOC_INSTALL_PKGCONFIGDIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig CACHE STRING
  "Where the pkg-config files of boundloc are installed, relative to the prefix")

install(DIRECTORY ${boundloc_SOURCE_DIR}/include/boundloc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  COMPONENT boundloc_development FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(FILES ${_gen_include}/boundloc/version.hpp ${_gen_include}/boundloc/capacities_config.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/boundloc
  COMPONENT boundloc_development)
if(TARGET boundloc_platform)
  set(_exclude_camera "")
  if(NOT _camera_exported)
    set(_exclude_camera PATTERN camera EXCLUDE)
  endif()
  # platform/node/: the onboard node's loop, whose library (boundloc_node) is not exported.
  install(DIRECTORY ${boundloc_SOURCE_DIR}/platform/include/boundloc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    COMPONENT boundloc_development FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" ${_exclude_camera}
    PATTERN node EXCLUDE)
endif()

install(TARGETS ${_boundloc_targets} EXPORT boundlocTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT boundloc_development
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT boundloc_runtime NAMELINK_COMPONENT boundloc_development
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT boundloc_runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT boundlocTargets NAMESPACE boundloc:: DESTINATION ${BOUNDLOC_INSTALL_CMAKEDIR}
  FILE boundlocTargets.cmake COMPONENT boundloc_development)
# The camera has its own export file, loaded (with OpenCV and AprilTag) only when a
# consumer asks for COMPONENTS camera, so core-only consumers need no OpenCV.
if(_camera_exported)
  install(TARGETS boundloc_camera EXPORT boundlocCameraTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT boundloc_development
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT boundlocCameraTargets NAMESPACE boundloc:: DESTINATION ${BOUNDLOC_INSTALL_CMAKEDIR}
    FILE boundlocCameraTargets.cmake COMPONENT boundloc_development)
endif()

# Package file: Eigen through find_dependency, plus what boundloc::platform links.
set(BOUNDLOC_EIGEN_MIN_VERSION 3.3)
set(BOUNDLOC_CONFIG_EXTRA_DEPS "")
if(_camera_exported)
  list(REMOVE_DUPLICATES _camera_opencv)
  list(JOIN _camera_opencv " " _comps)
  set(BOUNDLOC_CONFIG_EXTRA_DEPS "if(\"camera\" IN_LIST boundloc_FIND_COMPONENTS)\n")
  string(APPEND BOUNDLOC_CONFIG_EXTRA_DEPS "  find_dependency(OpenCV COMPONENTS ${_comps})\n")
  if(_camera_apriltag)
    string(APPEND BOUNDLOC_CONFIG_EXTRA_DEPS "  find_dependency(apriltag)\n")
  endif()
  string(APPEND BOUNDLOC_CONFIG_EXTRA_DEPS
    "  include(\"\${CMAKE_CURRENT_LIST_DIR}/boundlocCameraTargets.cmake\")\nendif()")
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/boundlocConfig.cmake.in
  ${boundloc_BINARY_DIR}/generated/boundlocConfig.cmake INSTALL_DESTINATION ${BOUNDLOC_INSTALL_CMAKEDIR})
# Semantic versioning: before 1.0 a minor step may break, so 0.1 accepts 0.1.x only.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_compat SameMinorVersion)
else()
  set(_compat SameMajorVersion)
endif()
write_basic_package_version_file(${boundloc_BINARY_DIR}/generated/boundlocConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY ${_compat})
install(FILES ${boundloc_BINARY_DIR}/generated/boundlocConfig.cmake
  ${boundloc_BINARY_DIR}/generated/boundlocConfigVersion.cmake
  DESTINATION ${BOUNDLOC_INSTALL_CMAKEDIR} COMPONENT boundloc_development)

# pkg-config: relocatable (prefix found from the .pc file's own folder); the Cflags
# repeat the core's public compile options, read from the target so they stay in sync.
file(RELATIVE_PATH BOUNDLOC_PC_RELPREFIX ${CMAKE_INSTALL_PREFIX}/${BOUNDLOC_INSTALL_PKGCONFIGDIR}
  ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" BOUNDLOC_PC_RELPREFIX "${BOUNDLOC_PC_RELPREFIX}")
get_target_property(_opts boundloc_core INTERFACE_COMPILE_OPTIONS)
set(BOUNDLOC_PC_CFLAGS "")
foreach(o IN LISTS _opts)
  if(NOT o MATCHES "\\$<")
    string(APPEND BOUNDLOC_PC_CFLAGS " ${o}")
  endif()
endforeach()
string(STRIP "${BOUNDLOC_PC_CFLAGS}" BOUNDLOC_PC_CFLAGS)
# Eigen as a system folder (GCC then ignores the -I of eigen3.pc for the same folder).
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(BOUNDLOC_PC_EIGEN_ISYSTEM "")
foreach(d IN LISTS _eigen_inc)
  string(APPEND BOUNDLOC_PC_EIGEN_ISYSTEM " -isystem ${d}")
endforeach()
string(STRIP "${BOUNDLOC_PC_EIGEN_ISYSTEM}" BOUNDLOC_PC_EIGEN_ISYSTEM)
configure_file(${CMAKE_CURRENT_LIST_DIR}/boundloc.pc.in ${boundloc_BINARY_DIR}/generated/boundloc.pc @ONLY)
set(_pc_files ${boundloc_BINARY_DIR}/generated/boundloc.pc)
if(TARGET boundloc_platform)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/boundloc-platform.pc.in
    ${boundloc_BINARY_DIR}/generated/boundloc-platform.pc @ONLY)
  list(APPEND _pc_files ${boundloc_BINARY_DIR}/generated/boundloc-platform.pc)
endif()
if(_camera_exported)
  set(BOUNDLOC_PC_CAMERA_REQUIRES "")
  if(_camera_apriltag)
    set(BOUNDLOC_PC_CAMERA_REQUIRES apriltag)
  endif()
  configure_file(${CMAKE_CURRENT_LIST_DIR}/boundloc-camera.pc.in
    ${boundloc_BINARY_DIR}/generated/boundloc-camera.pc @ONLY)
  list(APPEND _pc_files ${boundloc_BINARY_DIR}/generated/boundloc-camera.pc)
endif()
install(FILES ${_pc_files} DESTINATION ${BOUNDLOC_INSTALL_PKGCONFIGDIR} COMPONENT boundloc_development)
