# SPDX-License-Identifier: Apache-2.0
# Frame-to-domain latency on the bundled flight, by stage (Google Benchmark; host only,
# like every benchmark: not a ctest test). Needs the node's library (FramePipeline,
# camera), the MCAP reader, the pty replay (the recorded serial bytes through the real
# drivers) and OpenCV's imgcodecs (the frames are JPEG).
if(CMAKE_CROSSCOMPILING OR NOT TARGET boundloc_node OR NOT TARGET boundloc_mcap OR NOT TARGET boundloc_replay
   OR NOT TARGET opencv_imgcodecs)
  message(STATUS "boundloc: bench_frame_to_domain skipped (needs boundloc_node, boundloc_mcap, boundloc_replay, imgcodecs)")
  return()
endif()
add_executable(bench_frame_to_domain bench_frame_to_domain.cpp)
target_link_libraries(bench_frame_to_domain PRIVATE boundloc_node boundloc_replay boundloc_mcap opencv_imgcodecs
  benchmark::benchmark boundloc_flags)
target_compile_definitions(bench_frame_to_domain PRIVATE
  BOUNDLOC_FLIGHT_MCAP="${PROJECT_SOURCE_DIR}/tests/data/flight/flight.mcap")
