// SPDX-License-Identifier: Apache-2.0
// The link check of the capacities (boundloc/capacities_config.hpp): the one symbol
// every translation unit that includes the headers refers to, named after the values
// this library was built with (BOUNDLOC_CAPACITY_SYMBOL, set by
// toolchain/cmake/boundloc_capacities.cmake).
#include "boundloc/capacities.hpp"

namespace boundloc::detail {

extern const char BOUNDLOC_CAPACITY_SYMBOL = 0;

}  // namespace boundloc::detail
