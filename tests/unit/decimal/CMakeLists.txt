# SPDX-License-Identifier: Apache-2.0
# Outward decimal reading (boundloc/decimal.hpp); checked against MPFR's directed rounding on the host.
boundloc_add_gtest(test_decimal_unit SOURCES test_decimal.cpp LIBS boundloc::core TIMEOUT 120)
if(NOT CMAKE_CROSSCOMPILING)
  find_path(BOUNDLOC_MPFR_INCLUDE_DIR mpfr.h)
  find_library(BOUNDLOC_MPFR_LIBRARY mpfr)
  find_library(BOUNDLOC_GMP_LIBRARY gmp)
  if(BOUNDLOC_MPFR_INCLUDE_DIR AND BOUNDLOC_MPFR_LIBRARY AND BOUNDLOC_GMP_LIBRARY)
    target_include_directories(test_decimal_unit PRIVATE ${BOUNDLOC_MPFR_INCLUDE_DIR})
    target_link_libraries(test_decimal_unit PRIVATE ${BOUNDLOC_MPFR_LIBRARY} ${BOUNDLOC_GMP_LIBRARY})
    target_compile_definitions(test_decimal_unit PRIVATE BOUNDLOC_HAVE_MPFR=1)
  endif()
endif()
# GCC 12 false positive in std::string concatenation (PR 105329).
target_compile_options(test_decimal_unit PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
