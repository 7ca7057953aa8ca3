# SPDX-License-Identifier: Apache-2.0
# Helper for the npm interoperability stage (tests/ci.d/51-npm-interop.sh); host only.
find_package(nlohmann_json 3 QUIET)
if(NOT CMAKE_CROSSCOMPILING AND nlohmann_json_FOUND)
  add_executable(mavlink_interop_tool mavlink_interop_tool.cpp)
  target_link_libraries(mavlink_interop_tool PRIVATE boundloc::core nlohmann_json::nlohmann_json boundloc_flags)
endif()
if(NOT CMAKE_CROSSCOMPILING AND nlohmann_json_FOUND AND TARGET boundloc_mcap)
  add_executable(mcap_summary mcap_summary.cpp)
  target_link_libraries(mcap_summary PRIVATE boundloc_mcap nlohmann_json::nlohmann_json boundloc_flags)
endif()
