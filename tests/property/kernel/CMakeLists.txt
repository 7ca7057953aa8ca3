# SPDX-License-Identifier: Apache-2.0
# Property tests of the interval kernel against MPFI/MPFR (host only: the oracle
# libraries are not cross-built). Counts scale with BOUNDLOC_PROPERTY_SCALE.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_path(BOUNDLOC_MPFI_INCLUDE_DIR mpfi.h)
find_library(BOUNDLOC_MPFI_LIBRARY mpfi)
find_library(BOUNDLOC_MPFR_LIBRARY mpfr)
find_library(BOUNDLOC_GMP_LIBRARY gmp)
if(NOT BOUNDLOC_MPFI_INCLUDE_DIR OR NOT BOUNDLOC_MPFI_LIBRARY OR NOT BOUNDLOC_MPFR_LIBRARY OR NOT BOUNDLOC_GMP_LIBRARY)
  message(STATUS "boundloc: MPFI/MPFR/GMP not found, kernel property tests skipped (apt install libmpfi-dev)")
  return()
endif()
boundloc_add_gtest(test_kernel_property
  SOURCES test_forward_property.cpp test_backward_property.cpp test_fast_property.cpp
  LIBS boundloc::core ${BOUNDLOC_MPFI_LIBRARY} ${BOUNDLOC_MPFR_LIBRARY} ${BOUNDLOC_GMP_LIBRARY}
  LABELS "property;host-only" TIMEOUT 600)
target_include_directories(test_kernel_property PRIVATE ${BOUNDLOC_MPFI_INCLUDE_DIR})
# GCC 12 false positive in std::string concatenation (PR 105329).
target_compile_options(test_kernel_property PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# The same forward checks compiled with -mfma: exercises the fma path of the
# error-free products (what AArch64 uses) on an x86-64 host with FMA.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  boundloc_add_gtest(test_kernel_property_fma
    SOURCES test_forward_property.cpp
    LIBS boundloc::core ${BOUNDLOC_MPFI_LIBRARY} ${BOUNDLOC_MPFR_LIBRARY} ${BOUNDLOC_GMP_LIBRARY}
    LABELS "property;host-only" TIMEOUT 600)
  target_include_directories(test_kernel_property_fma PRIVATE ${BOUNDLOC_MPFI_INCLUDE_DIR})
  target_compile_definitions(test_kernel_property_fma PRIVATE BOUNDLOC_PROPERTY_FMA=1)
  target_compile_options(test_kernel_property_fma PRIVATE -mfma $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endif()
