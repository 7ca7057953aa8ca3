# SPDX-License-Identifier: Apache-2.0
# Pure camera parts: landmark map and boxes, lens model with rigorous undistortion.
target_sources(boundloc_core PRIVATE landmark_map.cpp camera_model.cpp tag_observation.cpp tag_roi.cpp)
