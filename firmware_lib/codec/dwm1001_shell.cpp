// SPDX-License-Identifier: Apache-2.0
#include "boundloc/codec/dwm1001_shell.hpp"

#include <cmath>

#include "boundloc/codec/sample_header.hpp"

namespace boundloc::codec {
namespace {

struct Tok {
  const char* p;
  std::size_t n;
};

// Splits s at commas into at most kMax tokens; returns the count.
constexpr std::size_t kMaxTok = 64;
std::size_t split(const char* s, std::size_t n, Tok* out) noexcept {
  std::size_t k = 0, start = 0;
  for (std::size_t i = 0; i <= n && k < kMaxTok; ++i) {
    if (i == n || s[i] == ',') {
      out[k++] = {s + start, i - start};
      start = i + 1;
    }
  }
  return k;
}

bool eq(const Tok& t, const char* lit) noexcept {
  std::size_t i = 0;
  for (; lit[i] != '\0'; ++i)
    if (i >= t.n || t.p[i] != lit[i]) return false;
  return i == t.n;
}

// [-]digits[.digits] with at most 9 integer and 3 fraction digits.
bool number(const Tok& t, double& v) noexcept {
  std::size_t i = 0;
  bool neg = false;
  if (i < t.n && t.p[i] == '-') {
    neg = true;
    ++i;
  }
  std::int64_t m = 0;
  int ints = 0, fracs = 0;
  // Digit limits are checked before accumulating, so m stays below 10^12.
  for (; i < t.n && t.p[i] >= '0' && t.p[i] <= '9'; ++i, ++ints) {
    if (ints == 9) return false;
    m = m * 10 + (t.p[i] - '0');
  }
  if (i < t.n && t.p[i] == '.') {
    ++i;
    for (; i < t.n && t.p[i] >= '0' && t.p[i] <= '9'; ++i, ++fracs) {
      if (fracs == 3) return false;
      m = m * 10 + (t.p[i] - '0');
    }
  }
  if (i != t.n || ints == 0) return false;
  double scale = 1.0;
  for (int k = 0; k < fracs; ++k) scale *= 10.0;
  v = static_cast<double>(neg ? -m : m) / scale;
  return true;
}

bool hex_id(const Tok& t, std::uint32_t& v) noexcept {
  if (t.n == 0 || t.n > 4) return false;
  v = 0;
  for (std::size_t i = 0; i < t.n; ++i) {
    const char c = t.p[i];
    const int d = (c >= '0' && c <= '9')   ? c - '0'
                  : (c >= 'A' && c <= 'F') ? c - 'A' + 10
                  : (c >= 'a' && c <= 'f') ? c - 'a' + 10
                                           : -1;
    if (d < 0) return false;
    v = v * 16 + static_cast<std::uint32_t>(d);
  }
  return true;
}

bool anchor_label(const Tok& t) noexcept {
  if (t.n < 3 || t.n > 4 || t.p[0] != 'A' || t.p[1] != 'N') return false;
  for (std::size_t i = 2; i < t.n; ++i)
    if (t.p[i] < '0' || t.p[i] > '9') return false;
  return true;
}

}  // namespace

void Dwm1001ShellDecoder::feed(std::span<const std::uint8_t> bytes, std::uint64_t t_rx_us,
                               hal::SampleSink& sink) noexcept {
  counters_.bytes_fed += bytes.size();
  for (std::uint8_t b : bytes) {
    if (b == '\n' || b == '\r') {
      if (overflow_) {
        ++counters_.bad_length;
        counters_.bytes_skipped += n_;
      } else if (n_ > 0) {
        line(t_rx_us, sink);
      }
      ++counters_.bytes_skipped;  // line terminators carry no data
      n_ = 0;
      overflow_ = false;
      continue;
    }
    if (n_ < kDwmShellMaxLine) buf_[n_++] = static_cast<char>(b);
    else {
      overflow_ = true;
      ++counters_.bytes_skipped;
    }
  }
}

void Dwm1001ShellDecoder::line(std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept {
  Tok t[kMaxTok];
  const std::size_t k = split(buf_, n_, t);
  std::size_t i = 0;
  bool any = false;
  auto pos_group = [&](std::size_t at) noexcept {
    double x = 0, y = 0, z = 0, q = 0;
    if (at + 4 < k && number(t[at + 1], x) && number(t[at + 2], y) && number(t[at + 3], z) && number(t[at + 4], q) &&
        q >= 0 && q <= 100 && q == std::floor(q)) {
      hal::PositionSample p = make_sample<hal::PositionSample>(t_rx_us, cfg_.source, kDwmShellQuantM);
      p.x_m = x;
      p.y_m = y;
      p.z_m = z;
      p.quality_pct = static_cast<std::uint8_t>(q);
      ++counters_.samples;
      sink.on_position(p);
      any = true;
    } else {
      ++counters_.bad_value;
    }
  };
  if (k >= 2 && eq(t[0], "DIST")) {
    i = 2;  // the count is advisory: garbled lines lose groups, so groups are parsed as found
    while (i < k) {
      if (eq(t[i], "POS")) {
        pos_group(i);
        break;
      }
      if (!anchor_label(t[i])) {
        ++i;  // resynchronise on the next ANn label
        continue;
      }
      double x = 0, y = 0, z = 0, d = 0;
      std::uint32_t id = 0;
      if (i + 5 < k && hex_id(t[i + 1], id) && number(t[i + 2], x) && number(t[i + 3], y) && number(t[i + 4], z) &&
          number(t[i + 5], d) && d > 0.0 && d <= cfg_.max_range_m) {
        hal::RangeSample s = make_sample<hal::RangeSample>(t_rx_us, cfg_.source, kDwmShellQuantM);
        s.from_node = cfg_.self_node;
        s.to_node = id;
        s.range_m = d;
        ++counters_.samples;
        sink.on_range(s);
        any = true;
        i += 6;
      } else {
        ++counters_.bad_value;
        ++i;
      }
    }
  } else if (k >= 1 && eq(t[0], "POS")) {
    pos_group(0);
  } else {
    ++counters_.frames_ignored;
    counters_.bytes_skipped += n_;
    return;
  }
  if (any) ++counters_.frames_ok;
}

}  // namespace boundloc::codec
