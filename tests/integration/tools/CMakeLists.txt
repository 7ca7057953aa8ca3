# SPDX-License-Identifier: Apache-2.0
# The command-line convention of every executable (issue 17): --help exits 0 and names the
# options, an unknown option or a bad number exits 2 naming the option; whole stdout lines
# with `> log 2>&1`; boundloc-sim's report folder. Host only; each tool found is tested.
if(CMAKE_CROSSCOMPILING OR NOT TARGET boundloc_sim_common)  # its nlohmann_json reads the JSON lines
  return()
endif()
boundloc_add_gtest(test_tool_conventions SOURCES test_tool_conventions.cpp LIBS boundloc_sim_common
  LABELS "integration;host-only" TIMEOUT 120)
foreach(tool boundloc-node boundloc-demo boundloc-solve boundloc-sim boundloc-replay boundloc-synth-recording
        boundloc-record boundloc-flight-gen boundloc-flight-replay boundloc-team-replay boundloc-camera-eval
        boundloc-corner-accuracy)
  if(TARGET ${tool})
    string(REPLACE "-" "_" id ${tool})
    string(TOUPPER ${id} id)
    target_compile_definitions(test_tool_conventions PRIVATE ${id}_EXE="$<TARGET_FILE:${tool}>")
    add_dependencies(test_tool_conventions ${tool})
  endif()
endforeach()
