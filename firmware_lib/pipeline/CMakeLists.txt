# SPDX-License-Identifier: Apache-2.0
# Epoch assembly: samples and teammates' messages -> one Problem per epoch.
target_sources(boundloc_core PRIVATE clock_offset.cpp epoch_assembler.cpp image_rate.cpp)
