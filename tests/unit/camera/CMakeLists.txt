# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_camera_unit SOURCES test_landmark_map.cpp test_camera_model.cpp test_tag_observation.cpp
  test_tag_roi.cpp
  LIBS boundloc::core boundloc_test_alloc TIMEOUT 120)
