# SPDX-License-Identifier: Apache-2.0
# boundloc-record: raw serial capture into MCAP.
if(NOT TARGET boundloc_platform OR NOT TARGET boundloc_mcap)
  return()
endif()
add_executable(boundloc-record record_main.cpp)
target_link_libraries(boundloc-record PRIVATE boundloc_mcap boundloc::platform boundloc_cli boundloc_flags)
