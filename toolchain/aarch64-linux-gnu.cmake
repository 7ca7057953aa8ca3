# SPDX-License-Identifier: Apache-2.0
# Companion computer target: 64-bit ARM Linux with Debian's cross compiler.
# ctest runs the test binaries through qemu user emulation.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(_triple aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${_triple}-gcc)
set(CMAKE_CXX_COMPILER ${_triple}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${_triple})

find_program(BOUNDLOC_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static)
if(BOUNDLOC_QEMU_AARCH64)
  # With Debian's multiarch libc6:arm64 installed (toolchain/install-deps.sh does, for
  # the node's OpenCV), run on its own loader and libraries: under -L the cross
  # package's loader would pick up the multiarch libc of another build, which hangs.
  if(EXISTS /lib/${_triple}/libc.so.6 AND EXISTS /lib/ld-linux-aarch64.so.1)
    set(CMAKE_CROSSCOMPILING_EMULATOR ${BOUNDLOC_QEMU_AARCH64})
  else()
    set(CMAKE_CROSSCOMPILING_EMULATOR ${BOUNDLOC_QEMU_AARCH64} -L /usr/${_triple})
  endif()
endif()

# Target libraries come from /usr/<triple> and Debian multiarch; header-only
# packages (Eigen) and CMake package files may come from the host.
set(CMAKE_FIND_ROOT_PATH /usr/${_triple})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
