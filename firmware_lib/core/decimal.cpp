// SPDX-License-Identifier: Apache-2.0
#include "boundloc/decimal.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cstdint>

namespace boundloc {
namespace {

// A double has at most 767 significant decimal digits; more input digits than this
// only matter for the order, which one "more nonzero digits follow" flag keeps.
constexpr std::size_t kMaxDigits = 800;

/// A positive decimal 0.d1 d2 ... dn x 10^exp10 with d1 != 0 and dn != 0 (n may be
/// truncated at kMaxDigits, `more` then says nonzero digits followed).
struct Digits {
  std::array<char, kMaxDigits> d{};
  std::size_t n = 0;
  long long exp10 = 0;
  bool more = false;
};

/// Parses the syntax; zero is n == 0. negative is the sign.
bool scan(std::string_view s, Digits& out, bool& negative) noexcept {
  std::size_t i = 0;
  negative = false;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
  long long int_digits = 0;  // digits before the point, leading zeros included
  long long first_nz = -1;   // index among all mantissa digits of the first nonzero one
  long long n_mant = 0;
  long long last_nz = -1;
  bool point = false;
  const std::size_t mant_start = i;
  for (; i < s.size(); ++i) {  // bounded by the text length
    const char c = s[i];
    if (c == '.') {
      if (point) return false;
      point = true;
      continue;
    }
    if (c < '0' || c > '9') break;
    if (!point) ++int_digits;
    if (c != '0') {
      if (first_nz < 0) first_nz = n_mant;
      last_nz = n_mant;
    }
    ++n_mant;
  }
  if (n_mant == 0) return false;
  long long exp = 0;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    bool eneg = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) eneg = s[i++] == '-';
    if (i >= s.size()) return false;
    for (; i < s.size(); ++i) {
      if (s[i] < '0' || s[i] > '9') return false;
      if (exp < 100000000) exp = exp * 10 + (s[i] - '0');  // saturates far beyond any double
    }
    if (eneg) exp = -exp;
  }
  if (i != s.size()) return false;
  out.n = 0;
  out.more = false;
  if (first_nz < 0) return true;  // zero
  out.exp10 = int_digits - first_nz + exp;
  long long k = 0;
  for (std::size_t j = mant_start; j < s.size() && k <= last_nz; ++j) {  // bounded by the text length
    const char c = s[j];
    if (c == '.') continue;
    if (k >= first_nz) {
      if (out.n < kMaxDigits) out.d[out.n++] = c;
      else if (c != '0') out.more = true;
    }
    ++k;
  }
  while (out.n > 0 && out.d[out.n - 1] == '0') --out.n;  // only after truncation
  return true;
}

/// Big unsigned integer in base 1e9, little endian (fits m * 5^1074 < 10^768).
struct Big {
  static constexpr std::size_t kLimbs = 90;
  std::array<std::uint32_t, kLimbs> limb{};
  std::size_t n = 0;
  void mul(std::uint64_t f) noexcept {  // f < 2^32
    std::uint64_t carry = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t v = static_cast<std::uint64_t>(limb[i]) * f + carry;
      limb[i] = static_cast<std::uint32_t>(v % 1000000000u);
      carry = v / 1000000000u;
    }
    while (carry != 0 && n < kLimbs) {  // at most 3 more limbs
      limb[n++] = static_cast<std::uint32_t>(carry % 1000000000u);
      carry /= 1000000000u;
    }
  }
};

/// The exact decimal digits of a finite double x > 0.
void expand(double x, Digits& out) noexcept {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int be = static_cast<int>((bits >> 52) & 0x7ff);
  std::uint64_t m = bits & ((std::uint64_t{1} << 52) - 1);
  int e = -1074;
  if (be != 0) {
    m |= std::uint64_t{1} << 52;
    e = be - 1075;
  }
  Big b;
  b.limb[0] = static_cast<std::uint32_t>(m % 1000000000u);
  b.limb[1] = static_cast<std::uint32_t>((m / 1000000000u) % 1000000000u);
  b.limb[2] = static_cast<std::uint32_t>(m / 1000000000000000000u);
  b.n = b.limb[2] != 0 ? 3 : (b.limb[1] != 0 ? 2 : 1);
  // x = m 2^e; for e < 0, x = (m 5^-e) 10^e.
  for (int k = e; k > 0; k -= 16) b.mul(std::uint64_t{1} << (k < 16 ? k : 16));
  for (int k = -e; k > 0; k -= 13) {
    std::uint64_t f = 1;
    for (int j = 0; j < (k < 13 ? k : 13); ++j) f *= 5;
    b.mul(f);
  }
  std::array<char, Big::kLimbs * 9> buf{};
  std::size_t len = 0;
  for (std::size_t i = b.n; i-- > 0;) {
    char nine[9];
    std::uint32_t v = b.limb[i];
    for (int j = 8; j >= 0; --j) {
      nine[j] = static_cast<char>('0' + v % 10);
      v /= 10;
    }
    int j = 0;
    if (len == 0)
      while (j < 8 && nine[j] == '0') ++j;  // leading zeros of the top limb
    for (; j < 9; ++j) buf[len++] = nine[j];
  }
  out.exp10 = static_cast<long long>(len) + (e < 0 ? e : 0);
  while (len > 0 && buf[len - 1] == '0') --len;
  out.n = len;
  out.more = false;
  for (std::size_t i = 0; i < len; ++i) out.d[i] = buf[i];
}

/// Sign of a - b for two positive decimals.
int compare_pos(const Digits& a, const Digits& b) noexcept {
  if (a.exp10 != b.exp10) return a.exp10 < b.exp10 ? -1 : 1;
  const std::size_t n = a.n < b.n ? a.n : b.n;
  for (std::size_t i = 0; i < n; ++i)
    if (a.d[i] != b.d[i]) return a.d[i] < b.d[i] ? -1 : 1;
  if (a.n != b.n) return a.n < b.n ? -1 : 1;
  if (a.more != b.more) return a.more ? 1 : -1;
  return 0;
}

/// Sign of (the decimal) - x, for a finite double x; dec is |decimal|, n == 0 for zero.
int compare(const Digits& dec, bool negative, double x) noexcept {
  const int sd = dec.n == 0 ? 0 : (negative ? -1 : 1);
  const int sx = x > 0.0 ? 1 : (x < 0.0 ? -1 : 0);
  if (sd != sx || sd == 0) return sd < sx ? -1 : (sd > sx ? 1 : 0);
  Digits ex;
  expand(sx > 0 ? x : -x, ex);
  const int c = compare_pos(dec, ex);
  return sd > 0 ? c : -c;
}

}  // namespace

const char* decimal_error_text(DecimalError e) noexcept {
  switch (e) {
    case DecimalError::Ok: return "ok";
    case DecimalError::Syntax: return "not a decimal number";
    case DecimalError::OutOfRange: return "number out of the range of double";
  }
  return "?";
}

DecimalError decimal_enclosure(std::string_view text, Interval& out) noexcept {
  Digits dec;
  bool negative = false;
  if (!scan(text, dec, negative)) return DecimalError::Syntax;
  if (dec.n == 0) {
    out = Interval(0.0);
    return DecimalError::Ok;
  }
  if (dec.exp10 > 310) return DecimalError::OutOfRange;
  double d = 0.0;
  if (dec.exp10 >= -400) {  // else below every subnormal: d = 0 and the bracketing below
    std::string_view t = text;
    if (t.front() == '+') t.remove_prefix(1);
    const auto r = std::from_chars(t.data(), t.data() + t.size(), d);
    if (r.ptr != t.data() + t.size()) return DecimalError::Syntax;
    if (r.ec == std::errc::result_out_of_range) {
      if (dec.exp10 > 0) return DecimalError::OutOfRange;
      d = 0.0;
    } else if (r.ec != std::errc{}) {
      return DecimalError::Syntax;
    }
  }
  if (!(d - d == 0.0)) return DecimalError::OutOfRange;
  // Bracket the decimal between doubles: one step beyond d when from_chars rounds
  // correctly (checked, two expansions in all), a few more otherwise (bounded).
  const int c = compare(dec, negative, d);
  double lo = d, hi = d;
  bool bracketed = c == 0;
  for (int k = 0; k < 8 && !bracketed; ++k) {
    if (c < 0) lo = rnd::next_down(lo);
    else hi = rnd::next_up(hi);
    bracketed = c < 0 ? compare(dec, negative, lo) >= 0 : compare(dec, negative, hi) <= 0;
  }
  if (!bracketed) return DecimalError::OutOfRange;
  if (!(lo - lo == 0.0) || !(hi - hi == 0.0)) return DecimalError::OutOfRange;
  out = Interval(lo, hi);
  return DecimalError::Ok;
}

Interval integer_enclosure(long long v) noexcept {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  Interval out;
  (void)decimal_enclosure(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)), out);
  return out;
}

Interval integer_enclosure(unsigned long long v) noexcept {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  Interval out;
  (void)decimal_enclosure(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)), out);
  return out;
}

}  // namespace boundloc
