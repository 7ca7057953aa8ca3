# SPDX-License-Identifier: Apache-2.0
# boundloc_sim: scenario generation, campaigns, EKF baseline and the Markdown report
# of the simulation study (paper section V); boundloc-sim: the command-line tool.
add_library(boundloc_sim STATIC scenario.cpp campaign.cpp ekf.cpp markdown.cpp study.cpp export.cpp tracking.cpp shard.cpp
  validation.cpp outliers.cpp)
add_library(boundloc::sim ALIAS boundloc_sim)
target_include_directories(boundloc_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(boundloc_sim PUBLIC cxx_std_20)
target_link_libraries(boundloc_sim PUBLIC boundloc::core boundloc_report PRIVATE boundloc::platform boundloc_flags)
# The git description at configure time goes into every partial result file (shard.hpp).
find_package(Git QUIET)
set(_describe unknown)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0 OR _describe STREQUAL "")
    set(_describe unknown)
  endif()
endif()
set_source_files_properties(shard.cpp PROPERTIES COMPILE_DEFINITIONS "BOUNDLOC_SIM_GIT_DESCRIBE=\"${_describe}\"")
if(TARGET boundloc_sim_common)
  target_link_libraries(boundloc_sim PUBLIC boundloc_sim_common)
  target_compile_definitions(boundloc_sim PUBLIC BOUNDLOC_SIM_HAVE_COMMON=1)
endif()

add_executable(boundloc-sim main.cpp)
target_link_libraries(boundloc-sim PRIVATE boundloc_sim boundloc_cli boundloc_flags)
# Without --out the report goes to the build folder, never over the committed docs/report.
target_compile_definitions(boundloc-sim PRIVATE BOUNDLOC_SIM_DEFAULT_OUT="${PROJECT_BINARY_DIR}/report")
