// SPDX-License-Identifier: Apache-2.0
#include "boundloc/codec/nlink.hpp"

#include "boundloc/codec/checksum.hpp"
#include "boundloc/codec/sample_header.hpp"
#include "boundloc/codec/wire.hpp"

namespace boundloc::codec {
namespace {

// Frame marks (byte 1) and byte offsets from the frame's first byte (PROTOCOLS.md, section 1).
constexpr std::uint8_t kHeader = 0x55;
constexpr std::uint8_t kMarkAnchorFrame0 = 0x00;
constexpr std::uint8_t kMarkTagFrame0 = 0x01;
constexpr std::uint8_t kMarkNodeFrame2 = 0x04;
constexpr std::uint8_t kMarkNodeFrame3 = 0x05;
constexpr std::uint8_t kMaxMark = 0x09;
constexpr std::uint8_t kMaxRole = 6;
constexpr std::size_t kOffMark = 1;
constexpr std::size_t kOffLength = 2;  // u16, variable-length frames
constexpr std::size_t kOffRole = 4;
constexpr std::size_t kOffId = 5;
constexpr std::size_t kMinVariableLen = 5;  // header, mark, length, checksum

constexpr std::size_t kTagFrame0Len = 128;
constexpr std::size_t kTagFrame0OffId = 2;
constexpr std::size_t kTagFrame0OffDis = 22;  // 8 x i24, ranges to A0..A7
constexpr std::size_t kTagFrame0Anchors = 8;
constexpr std::size_t kTagFrame0OffSystemTime = 112;
constexpr std::size_t kAnchorFrame0Len = 896;
constexpr std::uint8_t kAnchorFrame0End = 0xEE;

constexpr std::size_t kNodeFrame3Fixed = 22;  // 21 header bytes + checksum
constexpr std::size_t kNodeFrame3Entry = 7;
constexpr std::size_t kNodeFrame3OffLocalTime = 6;
constexpr std::size_t kNodeFrame3OffSystemTime = 10;
constexpr std::size_t kNodeFrame3OffReserved = 14;
constexpr std::size_t kNodeFrame3OffVoltage = 18;
constexpr std::size_t kNodeFrame3OffCount = 20;
constexpr std::size_t kNodeFrame3OffEntries = 21;
constexpr std::size_t kNodeFrame2Fixed = 120;
constexpr std::size_t kNodeFrame2Entry = 13;
constexpr std::size_t kNodeFrame2OffCount = 118;
constexpr std::size_t kNodeFrame2OffEntries = 119;
// Offsets inside one range entry (NodeFrame3 and NodeFrame2).
constexpr std::size_t kEntryOffRole = 0;
constexpr std::size_t kEntryOffId = 1;
constexpr std::size_t kEntryOffDis = 2;  // i24, mm
constexpr std::size_t kEntryOffFpRssi = 5;
constexpr std::size_t kEntryOffRxRssi = 6;
constexpr std::size_t kEntry2OffSystemTime = 7;  // NodeFrame2 entries only

bool checksum_ok(std::span<const std::uint8_t> f) noexcept { return sum8(f.first(f.size() - 1)) == f[f.size() - 1]; }

}  // namespace

Verdict NlinkDecoder::check(std::span<const std::uint8_t> buf) noexcept {
  if (buf.size() < 2) return Verdict::need_more();
  const std::uint8_t mark = buf[kOffMark];
  if (mark == kMarkTagFrame0) {  // TagFrame0: fixed length with checksum
    if (buf.size() < kTagFrame0Len) return Verdict::need_more();
    return checksum_ok(buf.first(kTagFrame0Len)) ? Verdict::frame(kTagFrame0Len)
                                                 : Verdict::bad(DropReason::BadChecksum);
  }
  if (mark == kMarkAnchorFrame0) {  // AnchorFrame0: fixed length, ends with 0xEE, no checksum
    if (buf.size() < kAnchorFrame0Len) return Verdict::need_more();
    return buf[kAnchorFrame0Len - 1] == kAnchorFrame0End ? Verdict::frame(kAnchorFrame0Len)
                                                         : Verdict::bad(DropReason::BadChecksum);
  }
  if (mark > kMaxMark) return Verdict::bad(DropReason::BadHeader);
  if (buf.size() < kOffLength + 2) return Verdict::need_more();
  const std::size_t len = wire::u16(&buf[kOffLength]);
  const std::size_t min_len = mark == kMarkNodeFrame3   ? kNodeFrame3Fixed
                              : mark == kMarkNodeFrame2 ? kNodeFrame2Fixed
                                                        : kMinVariableLen;
  if (len < min_len || len > kNlinkMaxFrame) return Verdict::bad(DropReason::BadLength);
  // The entry count must agree with the length: a corrupt length is caught early.
  if (mark == kMarkNodeFrame3 && buf.size() > kNodeFrame3OffCount &&
      len != kNodeFrame3Fixed + kNodeFrame3Entry * buf[kNodeFrame3OffCount])
    return Verdict::bad(DropReason::BadLength);
  if (mark == kMarkNodeFrame2 && buf.size() > kNodeFrame2OffCount &&
      len != kNodeFrame2Fixed + kNodeFrame2Entry * buf[kNodeFrame2OffCount])
    return Verdict::bad(DropReason::BadLength);
  // Roles are 0..6: a cheap plausibility check before the weak 8-bit checksum.
  if ((mark == kMarkNodeFrame3 || mark == kMarkNodeFrame2) && buf.size() > kOffRole && buf[kOffRole] > kMaxRole)
    return Verdict::bad(DropReason::BadHeader);
  if (buf.size() < len) return Verdict::need_more();
  if (mark == kMarkNodeFrame3)
    for (std::size_t k = 0; k < buf[kNodeFrame3OffCount]; ++k)
      if (buf[kNodeFrame3OffEntries + kNodeFrame3Entry * k + kEntryOffRole] > kMaxRole)
        return Verdict::bad(DropReason::BadHeader);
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

void NlinkDecoder::on_frame(std::span<const std::uint8_t> f, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept {
  const std::uint8_t mark = f[kOffMark];
  if (mark == kMarkNodeFrame3) {
    ++counters_.frames_ok;
    const std::uint8_t self = f[kOffId];
    const std::uint64_t sys_us = static_cast<std::uint64_t>(wire::u32(&f[kNodeFrame3OffSystemTime])) * 1000u;
    const std::size_t n = f[kNodeFrame3OffCount];
    for (std::size_t k = 0; k < n; ++k) {  // n <= 255, checked against the length
      const std::uint8_t* e = &f[kNodeFrame3OffEntries + kNodeFrame3Entry * k];
      emit_range(self, e[kEntryOffId], wire::i24(&e[kEntryOffDis]), e[kEntryOffFpRssi], e[kEntryOffRxRssi], sys_us,
                 t_rx_us, sink);
    }
  } else if (mark == kMarkNodeFrame2) {
    ++counters_.frames_ok;
    const std::uint8_t self = f[kOffId];
    const std::size_t n = f[kNodeFrame2OffCount];
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint8_t* e = &f[kNodeFrame2OffEntries + kNodeFrame2Entry * k];
      const std::uint64_t sys_us = static_cast<std::uint64_t>(wire::u32(&e[kEntry2OffSystemTime])) * 1000u;
      emit_range(self, e[kEntryOffId], wire::i24(&e[kEntryOffDis]), e[kEntryOffFpRssi], e[kEntryOffRxRssi], sys_us,
                 t_rx_us, sink);
    }
  } else if (mark == kMarkTagFrame0) {
    ++counters_.frames_ok;
    const std::uint8_t self = f[kTagFrame0OffId];
    const std::uint64_t sys_us = static_cast<std::uint64_t>(wire::u32(&f[kTagFrame0OffSystemTime])) * 1000u;
    for (std::uint32_t k = 0; k < kTagFrame0Anchors; ++k)
      emit_range(self, k, wire::i24(&f[kTagFrame0OffDis + 3 * k]), 0, 0, sys_us, t_rx_us, sink);
  } else {
    ++counters_.frames_ignored;
  }
}

std::size_t encode_nlink_node_frame3(const NlinkNodeFrame3& f, std::span<std::uint8_t> out) noexcept {
  const std::size_t n = f.entries.size();
  const std::size_t len = kNodeFrame3Fixed + kNodeFrame3Entry * n;
  if (n > 255 || out.size() < len) return 0;
  std::uint8_t* p = out.data();
  p[0] = kHeader;
  p[kOffMark] = kMarkNodeFrame3;
  wire::put_u16(&p[kOffLength], static_cast<std::uint16_t>(len));
  p[kOffRole] = f.role;
  p[kOffId] = f.id;
  wire::put_u32(&p[kNodeFrame3OffLocalTime], f.local_time_ms);
  wire::put_u32(&p[kNodeFrame3OffSystemTime], f.system_time_ms);
  wire::put_u32(&p[kNodeFrame3OffReserved], 0);
  wire::put_u16(&p[kNodeFrame3OffVoltage], f.voltage_mv);
  p[kNodeFrame3OffCount] = static_cast<std::uint8_t>(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::uint8_t* e = &p[kNodeFrame3OffEntries + kNodeFrame3Entry * k];
    const NlinkNodeEntry& x = f.entries[k];
    e[kEntryOffRole] = x.role;
    e[kEntryOffId] = x.id;
    wire::put_i24(&e[kEntryOffDis], x.dis_mm);
    e[kEntryOffFpRssi] = x.fp_rssi_raw;
    e[kEntryOffRxRssi] = x.rx_rssi_raw;
  }
  p[len - 1] = sum8(std::span<const std::uint8_t>(p, len - 1));
  return len;
}

}  // namespace boundloc::codec
