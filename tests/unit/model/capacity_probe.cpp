// SPDX-License-Identifier: Apache-2.0
// A consumer of the capacities, compiled and linked by check_capacity_link.cmake.
#include <cstdio>

#include "boundloc/problem.hpp"

int main() {
  boundloc::Problem p;
  std::printf("kMaxRobots %zu, valid %d\n", boundloc::kMaxRobots, p.validate().ok() ? 1 : 0);
  return 0;
}
