// SPDX-License-Identifier: Apache-2.0
#include "boundloc/codec/nlink.hpp"

#include "boundloc/codec/checksum.hpp"
#include "boundloc/codec/sample_header.hpp"
#include "boundloc/codec/wire.hpp"

namespace boundloc::codec {
namespace {

constexpr std::size_t kTagFrame0Len = 128;
constexpr std::size_t kAnchorFrame0Len = 896;
constexpr std::size_t kNodeFrame3Fixed = 22;  // 21 header bytes + checksum
constexpr std::size_t kNodeFrame3Entry = 7;
constexpr std::size_t kNodeFrame2Fixed = 120;
constexpr std::size_t kNodeFrame2Entry = 13;

bool checksum_ok(std::span<const std::uint8_t> f) noexcept {
  return sum8(f.first(f.size() - 1)) == f[f.size() - 1];
}

}  // namespace

Verdict NlinkDecoder::check(std::span<const std::uint8_t> buf) noexcept {
  if (buf.size() < 2) return Verdict::need_more();
  const std::uint8_t mark = buf[1];
  if (mark == 0x01) {  // TagFrame0: fixed length with checksum
    if (buf.size() < kTagFrame0Len) return Verdict::need_more();
    return checksum_ok(buf.first(kTagFrame0Len)) ? Verdict::frame(kTagFrame0Len)
                                                 : Verdict::bad(DropReason::BadChecksum);
  }
  if (mark == 0x00) {  // AnchorFrame0: fixed length, ends with 0xEE, no checksum
    if (buf.size() < kAnchorFrame0Len) return Verdict::need_more();
    return buf[kAnchorFrame0Len - 1] == 0xEE ? Verdict::frame(kAnchorFrame0Len)
                                             : Verdict::bad(DropReason::BadChecksum);
  }
  if (mark > 0x09) return Verdict::bad(DropReason::BadHeader);
  if (buf.size() < 4) return Verdict::need_more();
  const std::size_t len = wire::u16(&buf[2]);
  const std::size_t min_len = mark == 0x05 ? kNodeFrame3Fixed : mark == 0x04 ? kNodeFrame2Fixed : 5;
  if (len < min_len || len > kNlinkMaxFrame) return Verdict::bad(DropReason::BadLength);
  // The entry count must agree with the length: a corrupt length is caught early.
  if (mark == 0x05 && buf.size() > 20 && len != kNodeFrame3Fixed + kNodeFrame3Entry * buf[20])
    return Verdict::bad(DropReason::BadLength);
  if (mark == 0x04 && buf.size() > 118 && len != kNodeFrame2Fixed + kNodeFrame2Entry * buf[118])
    return Verdict::bad(DropReason::BadLength);
  // Roles are 0..6: a cheap plausibility check before the weak 8-bit checksum.
  if ((mark == 0x05 || mark == 0x04) && buf.size() > 4 && buf[4] > 6) return Verdict::bad(DropReason::BadHeader);
  if (buf.size() < len) return Verdict::need_more();
  if (mark == 0x05)
    for (std::size_t k = 0; k < buf[20]; ++k)
      if (buf[21 + kNodeFrame3Entry * k] > 6) return Verdict::bad(DropReason::BadHeader);
  return checksum_ok(buf.first(len)) ? Verdict::frame(len) : Verdict::bad(DropReason::BadChecksum);
}

void NlinkDecoder::emit_range(std::uint32_t from, std::uint32_t to, std::int32_t dis_mm, std::uint8_t fp,
                              std::uint8_t rx, std::uint64_t device_time_us, std::uint64_t t_rx_us,
                              hal::SampleSink& sink) noexcept {
  const double range_m = static_cast<double>(dis_mm) / 1000.0;
  if (dis_mm < 0 || range_m > cfg_.max_range_m) {
    ++counters_.bad_value;
    return;
  }
  if (dis_mm == 0) {  // the module reports 0 for a node it could not range
    ++counters_.no_measurement;
    return;
  }
  hal::RangeSample s = make_sample<hal::RangeSample>(t_rx_us, cfg_.source, kNlinkRangeQuantM, device_time_us);
  s.from_node = from;
  s.to_node = to;
  s.range_m = range_m;
  s.fp_rssi_dbm = static_cast<float>(fp) / -2.0f;
  s.rx_rssi_dbm = static_cast<float>(rx) / -2.0f;
  ++counters_.samples;
  sink.on_range(s);
}

void NlinkDecoder::on_frame(std::span<const std::uint8_t> f, std::uint64_t t_rx_us,
                            hal::SampleSink& sink) noexcept {
  const std::uint8_t mark = f[1];
  if (mark == 0x05) {
    ++counters_.frames_ok;
    const std::uint8_t self = f[5];
    const std::uint64_t sys_us = static_cast<std::uint64_t>(wire::u32(&f[10])) * 1000u;
    const std::size_t n = f[20];
    for (std::size_t k = 0; k < n; ++k) {  // n <= 255, checked against the length
      const std::uint8_t* e = &f[21 + kNodeFrame3Entry * k];
      emit_range(self, e[1], wire::i24(&e[2]), e[5], e[6], sys_us, t_rx_us, sink);
    }
  } else if (mark == 0x04) {
    ++counters_.frames_ok;
    const std::uint8_t self = f[5];
    const std::size_t n = f[118];
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint8_t* e = &f[119 + kNodeFrame2Entry * k];
      const std::uint64_t sys_us = static_cast<std::uint64_t>(wire::u32(&e[7])) * 1000u;
      emit_range(self, e[1], wire::i24(&e[2]), e[5], e[6], sys_us, t_rx_us, sink);
    }
  } else if (mark == 0x01) {
    ++counters_.frames_ok;
    const std::uint8_t self = f[2];
    const std::uint64_t sys_us = static_cast<std::uint64_t>(wire::u32(&f[112])) * 1000u;
    for (std::uint32_t k = 0; k < 8; ++k) emit_range(self, k, wire::i24(&f[22 + 3 * k]), 0, 0, sys_us, t_rx_us, sink);
  } else {
    ++counters_.frames_ignored;
  }
}

std::size_t encode_nlink_node_frame3(const NlinkNodeFrame3& f, std::span<std::uint8_t> out) noexcept {
  const std::size_t n = f.entries.size();
  const std::size_t len = kNodeFrame3Fixed + kNodeFrame3Entry * n;
  if (n > 255 || out.size() < len) return 0;
  std::uint8_t* p = out.data();
  p[0] = 0x55;
  p[1] = 0x05;
  wire::put_u16(&p[2], static_cast<std::uint16_t>(len));
  p[4] = f.role;
  p[5] = f.id;
  wire::put_u32(&p[6], f.local_time_ms);
  wire::put_u32(&p[10], f.system_time_ms);
  wire::put_u32(&p[14], 0);
  wire::put_u16(&p[18], f.voltage_mv);
  p[20] = static_cast<std::uint8_t>(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::uint8_t* e = &p[21 + kNodeFrame3Entry * k];
    const NlinkNodeEntry& x = f.entries[k];
    e[0] = x.role;
    e[1] = x.id;
    wire::put_i24(&e[2], x.dis_mm);
    e[5] = x.fp_rssi_raw;
    e[6] = x.rx_rssi_raw;
  }
  p[len - 1] = sum8(std::span<const std::uint8_t>(p, len - 1));
  return len;
}

}  // namespace boundloc::codec
