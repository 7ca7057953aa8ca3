// SPDX-License-Identifier: Apache-2.0
#pragma once
// Dense-sampling count of the camera tests: 10^5 per edge or border side in a
// host build, 1/10 under ASan and on ARM64 (qemu), times BOUNDLOC_PROPERTY_SCALE.
#include <algorithm>
#include <cstdlib>

namespace boundloc::test {

inline int dense_count() {
  double n = 100000;
#if defined(__SANITIZE_ADDRESS__) || defined(__aarch64__)
  n = 10000;
#endif
  if (const char* e = std::getenv("BOUNDLOC_PROPERTY_SCALE")) {
    const double v = std::atof(e);
    if (v > 0.0) n *= v;
  }
  return static_cast<int>(std::clamp(n, 1000.0, 1e7));
}

}  // namespace boundloc::test
