// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// A small reader of the ITL text format of the IEEE 1788 test vectors (ITF1788):
///   testcase name { op arg ... = result ...; ... }
/// Arguments are intervals [lo, hi], [empty], [entire], [nai] (optionally with a
/// decoration suffix _com/_dac/_def/_trv/_ill) or plain numbers (the exponent of
/// pown). A decorated interval is read as its bare interval (IEEE 1788 section 12:
/// the interval part of a decorated result is the bare result); the case is marked
/// decorated. A NaI (or _ill) makes the case skip, there being no bare interval. Bounds are hex or decimal literals or +-infinity; a decimal lower bound
/// is read rounded down and an upper bound rounded up (strtod honours the
/// current rounding mode in glibc), so [0.1, 0.1] is the tightest double interval
/// containing the real one tenth.
#include <string>
#include <vector>

#include "boundloc/interval.hpp"

namespace boundloc::itl {

struct Value {
  enum class Kind { Interval, Number } kind = Kind::Interval;
  Interval x = Interval::empty();
  double number = 0.0;
};

struct Case {
  std::string testcase;
  std::string op;
  std::vector<Value> args;
  std::vector<Value> results;
  int line = 0;
  std::string text;
  bool decorated = false;  ///< some value carried a decoration (checked on its bare interval)
  bool skip = false;       ///< NaI or an invalid literal: no bare-interval case to check
  std::string skip_reason;
};

/// Parses ITL text; malformed statements are reported in errors.
std::vector<Case> parse(const std::string& text, std::vector<std::string>& errors);

/// Reads a file into a string (empty when it cannot be read).
std::string read_file(const std::string& path);

/// Parses a bound literal rounded down (dir < 0) or up (dir > 0); false when malformed.
bool parse_bound(const std::string& s, int dir, double& out);

}  // namespace boundloc::itl
