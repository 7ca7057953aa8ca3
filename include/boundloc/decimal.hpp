// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Reading decimal numbers outward (formats/problem-v1.md, conventions: decimals).
///
/// A decimal such as `0.1` has no double equal to it. decimal_enclosure() gives the
/// tightest interval of doubles that contains the decimal's real value: the point
/// [d, d] when the decimal is exactly a double (`0.5`, `3`, `1e-3` is not one), else
/// the one-ulp interval between the two doubles around it. The exactness test is
/// exact: the double from std::from_chars is expanded to all its decimal digits
/// (at most 767 significant ones) with fixed-size integer arithmetic and compared
/// digit by digit with the text, so nothing depends on the rounding mode or on
/// from_chars rounding correctly. No heap, no exceptions, bounded loops (the work is
/// linear in the text length plus a fixed ~10^5 limb operations).
#include <string_view>

#include "boundloc/interval.hpp"

namespace boundloc {

/// Why a decimal could not be read.
enum class DecimalError : unsigned char {
  Ok,
  Syntax,      ///< not `[+-]digits[.digits][(e|E)[+-]digits]` (no inf, nan, hex, blanks)
  OutOfRange,  ///< magnitude beyond the largest double
};

/// Short English text of a DecimalError.
[[nodiscard]] const char* decimal_error_text(DecimalError e) noexcept;

/// The interval of doubles enclosing the real value of `text` (see the file comment);
/// out is set only on Ok. Values below the smallest subnormal give [0, 2^-1074]
/// (or its negative), never a wrong point.
[[nodiscard]] DecimalError decimal_enclosure(std::string_view text, Interval& out) noexcept;

/// The enclosure of an integer (exact up to 2^53 in magnitude, else one ulp wide).
[[nodiscard]] Interval integer_enclosure(long long v) noexcept;
/// The enclosure of an unsigned integer.
[[nodiscard]] Interval integer_enclosure(unsigned long long v) noexcept;

}  // namespace boundloc
