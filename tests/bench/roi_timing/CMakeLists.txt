# SPDX-License-Identifier: Apache-2.0
# boundloc-roi-timing: regions against the whole frame on dumped frames and domains, built
# for the host and for the ARM64 target (run there under qemu: a ratio, not a time).
if(NOT TARGET boundloc_camera)
  return()
endif()
add_executable(boundloc-roi-timing roi_timing.cpp)
target_link_libraries(boundloc-roi-timing PRIVATE boundloc_camera boundloc_flags)
