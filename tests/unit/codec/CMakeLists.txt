# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_codec
  SOURCES test_checksum.cpp test_nlink.cpp test_benewake.cpp test_dwm1001.cpp test_dwm1001_shell.cpp test_mavlink.cpp
          test_coop.cpp test_sample_header.cpp test_frame_scanner.cpp test_signing.cpp
          test_codec_alloc.cpp
  LIBS boundloc::core boundloc_test_alloc
  LABELS codec
  TIMEOUT 120)
