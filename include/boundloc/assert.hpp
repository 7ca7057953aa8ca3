// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace boundloc {

/// Called on a broken precondition (a programmer error, never bad input): a place to
/// log, flush and tell the watchdog. When it returns, the library calls std::abort():
/// nothing after a broken precondition can be trusted.
using AssertHandler = void (*)(const char* expr, const char* file, int line) noexcept;

/// Installs the handler (nullptr: none, abort at once). Not thread-safe: call at start-up.
void set_assert_handler(AssertHandler handler) noexcept;

/// Reports a failed assertion through the installed handler, then aborts.
[[noreturn]] void assert_failed(const char* expr, const char* file, int line) noexcept;

}  // namespace boundloc

/// Checks a precondition; on failure calls the installed handler.
#define BOUNDLOC_ASSERT(cond) ((cond) ? static_cast<void>(0) : ::boundloc::assert_failed(#cond, __FILE__, __LINE__))
