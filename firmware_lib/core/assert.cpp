// SPDX-License-Identifier: Apache-2.0
#include "boundloc/assert.hpp"

#include <cstdlib>

namespace boundloc {
namespace {
void default_handler(const char*, const char*, int) noexcept { std::abort(); }
AssertHandler g_handler = &default_handler;
}  // namespace

void set_assert_handler(AssertHandler handler) noexcept { g_handler = handler ? handler : &default_handler; }

void assert_failed(const char* expr, const char* file, int line) noexcept {
  g_handler(expr, file, line);
  std::abort();
}

}  // namespace boundloc
