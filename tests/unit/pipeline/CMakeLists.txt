# SPDX-License-Identifier: Apache-2.0
boundloc_add_gtest(test_pipeline SOURCES test_epoch_assembler.cpp test_image_rate.cpp LIBS boundloc::core boundloc_test_alloc LABELS pipeline TIMEOUT 60)
