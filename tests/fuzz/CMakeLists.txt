# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets for every decoder and every file/stream reader. Each target is one
# source defining LLVMFuzzerTestOneInput, built two ways:
# - with BOUNDLOC_FUZZ=ON and clang (preset `fuzz`): fuzz_<name>, linked with
#   -fsanitize=fuzzer (the preset instruments everything with fuzzer-no-link, ASan, UBSan);
#   tests/ci.d/50-fuzz.sh runs each for a bounded time;
# - otherwise: fuzz_replay_<name> (driver replay_main.cpp) and the ctest test
#   fuzz_corpus.<name>, which replays the regression corpus corpus/<name>/.
option(BOUNDLOC_FUZZ "Build the libFuzzer executables (clang only)" OFF)
if(BOUNDLOC_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BOUNDLOC_FUZZ needs clang (cmake --preset fuzz)")
endif()

function(boundloc_fuzz_target name)
  cmake_parse_arguments(A "" "" "LIBS;REQUIRES" ${ARGN})
  foreach(t ${A_REQUIRES})
    if(NOT TARGET ${t})
      return()
    endif()
  endforeach()
  if(BOUNDLOC_FUZZ)
    set(exe fuzz_${name})
    add_executable(${exe} fuzz_${name}.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_replay_${name})
    add_executable(${exe} fuzz_${name}.cpp replay_main.cpp)
    add_test(NAME fuzz_corpus.${name} COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus.${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${A_LIBS} boundloc_flags)
endfunction()

foreach(codec nlink benewake dwm1001 dwm1001_shell mavlink coop)
  boundloc_fuzz_target(${codec} LIBS boundloc::core)
endforeach()
boundloc_fuzz_target(landmark_map LIBS boundloc::core)
boundloc_fuzz_target(mcap LIBS boundloc_mcap REQUIRES boundloc_mcap)
boundloc_fuzz_target(problem LIBS boundloc_sim_common REQUIRES boundloc_sim_common)
boundloc_fuzz_target(sequence LIBS boundloc_sim_common REQUIRES boundloc_sim_common)
boundloc_fuzz_target(node_config LIBS boundloc_node REQUIRES boundloc_node)
boundloc_fuzz_target(calibration LIBS boundloc_camera REQUIRES boundloc_camera)
