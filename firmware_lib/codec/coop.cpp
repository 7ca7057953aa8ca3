// SPDX-License-Identifier: Apache-2.0
#include "boundloc/codec/coop.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "boundloc/codec/checksum.hpp"
#include "boundloc/codec/sha256.hpp"
#include "boundloc/codec/wire.hpp"

namespace boundloc::codec {
namespace {

constexpr std::uint8_t kFlagAttitude = 0x01, kFlagAltitude = 0x02, kFlagBaseRange = 0x04, kFlagDomain = 0x08,
                       kFlagSigned = 0x80;
constexpr std::uint8_t kSectionFlags = 0x0F;
constexpr double kTwoPi = 6.283185307179586;
// Bounds of a shared domain's angles, rad (floats, so that outward rounding stays inside).
constexpr double kDomainTiltLimit = 4.0, kDomainYawLimit = 16.0;

// Body length without the domain section (which follows the echoes).
std::size_t body_len(std::uint8_t flags, std::size_t n_img, std::size_t n_rng, std::size_t n_echo) noexcept {
  return kCoopHeaderLen - 8 + ((flags & kFlagAttitude) ? 28 : 0) + ((flags & kFlagAltitude) ? 12 : 0) +
         ((flags & kFlagBaseRange) ? 12 : 0) + 22 * n_img + 13 * n_rng + 19 * n_echo;
}
std::size_t domain_len(std::size_t n_boxes) noexcept { return kCoopDomainLen + kCoopDomainBoxLen * n_boxes; }
// Version 1: a 20-byte header, no echoes; only its length and checksum are checked.
constexpr std::uint8_t kVersion1 = 1;
constexpr std::size_t kV1HeaderLen = 20;
constexpr std::size_t kV1MaxFrame = kV1HeaderLen + 28 + 12 + 12 + 22 * kCoopMaxImagePoints + 13 * kCoopMaxRanges + 2;
static_assert(kV1MaxFrame <= kCoopMaxFrame, "a version-1 frame fits the scanner");

float round_down(double x) noexcept {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float round_up(double x) noexcept {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

bool valid(const Interval& i) noexcept { return !i.is_empty() && std::isfinite(i.lb()) && std::isfinite(i.ub()); }
bool within(const Interval& i, double lim) noexcept { return valid(i) && i.lb() >= -lim && i.ub() <= lim; }

}  // namespace

// The limits are floats: a value within them stays within after the outward rounding to f32.
bool coop_domain_ok(const CoopDomain& d) noexcept {
  if (d.status > SolveStatus::CapacityReached || d.boxes.size() > kCoopMaxDomainBoxes) return false;
  for (std::size_t k = 0; k < 3; ++k)
    if (!within(d.hull[k], kCoopMaxDomainCoordM)) return false;
  if (!within(d.hull[pose::kRoll], kDomainTiltLimit) || !within(d.hull[pose::kPitch], kDomainTiltLimit) ||
      !within(d.hull[pose::kYaw], kDomainYawLimit))
    return false;
  for (std::size_t b = 0; b < d.boxes.size(); ++b)
    if (!within(d.boxes[b][0], kCoopMaxDomainCoordM) || !within(d.boxes[b][1], kCoopMaxDomainCoordM) ||
        !within(d.boxes[b][2], kDomainYawLimit))
      return false;
  return true;
}

namespace {

std::uint8_t* put_interval(std::uint8_t* p, const Interval& i) noexcept {
  wire::put_f32(p, round_down(i.lb()));
  wire::put_f32(p + 4, round_up(i.ub()));
  return p + 8;
}
// Reads [lo, hi]; false for NaN, infinite or reversed bounds.
bool get_interval(const std::uint8_t*& p, Interval& out) noexcept {
  const float lo = wire::f32(p), hi = wire::f32(p + 4);
  p += 8;
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) return false;
  out = Interval(lo, hi);
  return true;
}

// First 6 bytes of HMAC-SHA-256(key, frame through CRC ‖ link id ‖ timestamp): signed_part holds
// all of these, the 7 signature bytes before the MAC included.
std::array<std::uint8_t, 6> coop_mac(const std::array<std::uint8_t, 32>& key,
                                     std::span<const std::uint8_t> signed_part) noexcept {
  HmacSha256 h(key);
  h.update(signed_part);
  const auto d = h.finish();
  std::array<std::uint8_t, 6> s{};
  std::memcpy(s.data(), d.data(), s.size());
  return s;
}

std::size_t encode_impl(const CoopMessage& m, const CoopSigning* sign, std::span<std::uint8_t> out) noexcept;

}  // namespace

std::size_t encode_coop(const CoopMessage& m, std::span<std::uint8_t> out) noexcept {
  return encode_impl(m, nullptr, out);
}
std::size_t encode_coop_signed(const CoopMessage& m, const CoopSigning& s, std::span<std::uint8_t> out) noexcept {
  if (s.timestamp > kSignTimestampMax) return 0;
  return encode_impl(m, &s, out);
}

namespace {
std::size_t encode_impl(const CoopMessage& m, const CoopSigning* sign, std::span<std::uint8_t> out) noexcept {
  if (m.image_points.size() > kCoopMaxImagePoints || m.ranges.size() > kCoopMaxRanges ||
      m.echoes.size() > kCoopMaxEchoes)
    return 0;
  const std::uint8_t flags =
      static_cast<std::uint8_t>((m.has_attitude ? kFlagAttitude : 0) | (m.has_altitude ? kFlagAltitude : 0) |
                                (m.has_base_range ? kFlagBaseRange : 0) | (m.has_domain ? kFlagDomain : 0));
  if (m.has_attitude && !(valid(m.roll_rad) && valid(m.pitch_rad) && valid(m.yaw_rad))) return 0;
  if (m.has_altitude && !valid(m.z_m)) return 0;
  if (m.has_base_range && !valid(m.base_range_m)) return 0;
  if (m.has_domain && !coop_domain_ok(m.domain)) return 0;
  for (std::size_t k = 0; k < m.image_points.size(); ++k)
    if (!valid(m.image_points[k].u_px) || !valid(m.image_points[k].v_px)) return 0;
  for (std::size_t k = 0; k < m.ranges.size(); ++k)
    if (!valid(m.ranges[k].range_m)) return 0;
  const std::size_t blen = body_len(flags, m.image_points.size(), m.ranges.size(), m.echoes.size()) +
                           (m.has_domain ? domain_len(m.domain.boxes.size()) : 0);
  const std::size_t total = 8 + blen + 2 + (sign != nullptr ? kCoopSignatureLen : 0);
  if (out.size() < total) return 0;
  std::uint8_t* o = out.data();
  o[0] = 0xB1;
  o[1] = 0x0C;
  o[2] = kCoopVersion;
  o[3] = m.robot_id;
  wire::put_u16(&o[4], m.seq);
  wire::put_u16(&o[6], static_cast<std::uint16_t>(blen));
  wire::put_u64(&o[8], m.t_epoch_us);
  o[16] = static_cast<std::uint8_t>(flags | (sign != nullptr ? kFlagSigned : 0));
  o[17] = m.image_points.size();
  o[18] = m.ranges.size();
  o[19] = m.echoes.size();
  wire::put_u64(&o[20], m.t_send_us);
  std::uint8_t* p = &o[kCoopHeaderLen];
  if (m.has_attitude) {
    p = put_interval(p, m.roll_rad);
    p = put_interval(p, m.pitch_rad);
    p = put_interval(p, m.yaw_rad);
    wire::put_i32(p, m.attitude_dt_us);
    p += 4;
  }
  if (m.has_altitude) {
    p = put_interval(p, m.z_m);
    wire::put_i32(p, m.altitude_dt_us);
    p += 4;
  }
  if (m.has_base_range) {
    p = put_interval(p, m.base_range_m);
    wire::put_i32(p, m.base_range_dt_us);
    p += 4;
  }
  for (std::size_t k = 0; k < m.image_points.size(); ++k) {
    const CoopImagePoint& ip = m.image_points[k];
    wire::put_u16(p, ip.landmark_id);
    p = put_interval(p + 2, ip.u_px);
    p = put_interval(p, ip.v_px);
    wire::put_i32(p, ip.dt_us);
    p += 4;
  }
  for (std::size_t k = 0; k < m.ranges.size(); ++k) {
    const CoopRange& r = m.ranges[k];
    p[0] = r.peer_robot;
    p = put_interval(p + 1, r.range_m);
    wire::put_i32(p, r.dt_us);
    p += 4;
  }
  for (std::size_t k = 0; k < m.echoes.size(); ++k) {
    const CoopEcho& e = m.echoes[k];
    p[0] = e.robot_id;
    wire::put_u16(p + 1, e.seq);
    wire::put_u64(p + 3, e.t_send_us);
    wire::put_u64(p + 11, e.t_rx_us);
    p += 19;
  }
  if (m.has_domain) {
    const CoopDomain& d = m.domain;
    wire::put_i32(p, d.dt_us);
    wire::put_u32(p + 4, d.span_us);
    p[8] = static_cast<std::uint8_t>(d.status);
    p[9] = static_cast<std::uint8_t>(d.boxes.size());
    p += 10;
    for (std::size_t k = 0; k < 6; ++k) p = put_interval(p, d.hull[k]);
    for (std::size_t b = 0; b < d.boxes.size(); ++b)
      for (std::size_t k = 0; k < 3; ++k) p = put_interval(p, d.boxes[b][k]);
  }
  wire::put_u16(p, crc16(std::span<const std::uint8_t>(o + 2, 6 + blen)));
  if (sign != nullptr) {
    p += 2;
    p[0] = sign->link_id;
    wire::put_u32(p + 1, static_cast<std::uint32_t>(sign->timestamp));
    wire::put_u16(p + 5, static_cast<std::uint16_t>(sign->timestamp >> 32));
    const auto mac = coop_mac(sign->key, std::span<const std::uint8_t>(o, total - 6));
    std::memcpy(p + 7, mac.data(), mac.size());
  }
  return total;
}
}  // namespace

Verdict CoopDecoder::check(std::span<const std::uint8_t> buf) noexcept {
  if (buf.size() < 2) return Verdict::need_more();
  if (buf[1] != 0x0C) return Verdict::bad(DropReason::BadHeader);
  if (buf.size() < 3) return Verdict::need_more();
  if (buf[2] != kCoopVersion && buf[2] != kVersion1) return Verdict::bad(DropReason::BadHeader);
  if (buf.size() < 8) return Verdict::need_more();
  const std::size_t blen = wire::u16(&buf[6]);
  std::size_t total = 8 + blen + 2;
  if (buf[2] == kVersion1) {  // same length and checksum fields: checked whole, then skipped by on_frame()
    if (blen < kV1HeaderLen - 8 || total > kV1MaxFrame) return Verdict::bad(DropReason::BadLength);
  } else {
    if (blen < kCoopHeaderLen - 8 || total > kCoopMaxFrame) return Verdict::bad(DropReason::BadLength);
    if (buf.size() < kCoopHeaderLen) return Verdict::need_more();
    if (buf[17] > kCoopMaxImagePoints || buf[18] > kCoopMaxRanges || buf[19] > kCoopMaxEchoes ||
        (buf[16] & ~(kSectionFlags | kFlagSigned)) != 0)
      return Verdict::bad(DropReason::BadLength);
    std::size_t expect = body_len(buf[16], buf[17], buf[18], buf[19]);
    if (buf[16] & kFlagDomain) {  // its box count is in the section, right after the echoes
      const std::size_t at = 8 + expect + 9;
      if (blen < expect + kCoopDomainLen) return Verdict::bad(DropReason::BadLength);
      if (buf.size() <= at) return Verdict::need_more();
      if (buf[at] > kCoopMaxDomainBoxes) return Verdict::bad(DropReason::BadLength);
      expect += domain_len(buf[at]);
    }
    if (expect != blen) return Verdict::bad(DropReason::BadLength);
    if (buf[16] & kFlagSigned) total += kCoopSignatureLen;
  }
  if (buf.size() < total) return Verdict::need_more();
  if (crc16(buf.subspan(2, 6 + blen)) != wire::u16(&buf[8 + blen])) return Verdict::bad(DropReason::BadChecksum);
  if (buf[2] == kCoopVersion && (buf[16] & kFlagSigned) && auth_.has_key) {
    const auto mac = coop_mac(auth_.key, buf.first(total - 6));
    if (std::memcmp(mac.data(), &buf[total - 6], mac.size()) != 0) {
      ++forged_;
      return Verdict::bad(DropReason::BadChecksum);
    }
  }
  return Verdict::frame(total);
}

void CoopDecoder::on_frame(std::span<const std::uint8_t> f, std::uint64_t t_rx_us, CoopSink& sink) noexcept {
  if (f[2] == kVersion1) {  // its times are on an unknown clock: not used
    ++old_versions_;
    ++counters_.frames_ignored;
    return;
  }
  const bool is_signed = (f[16] & kFlagSigned) != 0;
  if (auth_.has_key) {
    if (is_signed) {
      const std::size_t s = f.size() - kCoopSignatureLen;
      const std::uint64_t ts = wire::u32(&f[s + 1]) | (static_cast<std::uint64_t>(wire::u16(&f[s + 5])) << 32);
      if (streams_.accept(f[3], 0, f[s], ts) != StreamVerdict::Accepted) {
        ++replayed_;
        ++counters_.frames_ignored;
        return;
      }
    } else if (auth_.require_signed) {
      ++unsigned_rejected_;
      ++counters_.frames_ignored;
      return;
    }
  }
  CoopMessage& m = msg_;
  m = CoopMessage{};
  m.robot_id = f[3];
  m.seq = wire::u16(&f[4]);
  m.t_epoch_us = wire::u64(&f[8]);
  const std::uint8_t flags = f[16] & kSectionFlags;
  // check() bounded the counts by the capacities
  const bool counts_fit = m.image_points.resize(f[17]) && m.ranges.resize(f[18]) && m.echoes.resize(f[19]);
  BOUNDLOC_ASSERT(counts_fit);
  m.t_send_us = wire::u64(&f[20]);
  const std::uint8_t* p = &f[kCoopHeaderLen];
  bool ok = true;
  auto angle_ok = [](const Interval& i, double lim) noexcept { return i.lb() >= -lim && i.ub() <= lim; };
  if (flags & kFlagAttitude) {
    m.has_attitude = true;
    ok = get_interval(p, m.roll_rad) && get_interval(p, m.pitch_rad) && get_interval(p, m.yaw_rad) &&
         angle_ok(m.roll_rad, kTwoPi) && angle_ok(m.pitch_rad, kTwoPi / 2) && angle_ok(m.yaw_rad, kTwoPi);
    m.attitude_dt_us = wire::i32(p);
    p += 4;
  }
  if (ok && (flags & kFlagAltitude)) {
    m.has_altitude = true;
    ok = get_interval(p, m.z_m);
    m.altitude_dt_us = wire::i32(p);
    p += 4;
  }
  if (ok && (flags & kFlagBaseRange)) {
    m.has_base_range = true;
    ok = get_interval(p, m.base_range_m) && m.base_range_m.lb() >= 0.0;
    m.base_range_dt_us = wire::i32(p);
    p += 4;
  }
  for (std::size_t k = 0; ok && k < m.image_points.size(); ++k) {
    CoopImagePoint& ip = m.image_points[k];
    ip.landmark_id = wire::u16(p);
    p += 2;
    ok = get_interval(p, ip.u_px) && get_interval(p, ip.v_px);
    ip.dt_us = wire::i32(p);
    p += 4;
  }
  for (std::size_t k = 0; ok && k < m.ranges.size(); ++k) {
    CoopRange& r = m.ranges[k];
    r.peer_robot = p[0];
    p += 1;
    ok = get_interval(p, r.range_m) && r.range_m.lb() >= 0.0;
    r.dt_us = wire::i32(p);
    p += 4;
  }
  for (std::size_t k = 0; ok && k < m.echoes.size(); ++k) {
    CoopEcho& e = m.echoes[k];
    e.robot_id = p[0];
    e.seq = wire::u16(p + 1);
    e.t_send_us = wire::u64(p + 3);
    e.t_rx_us = wire::u64(p + 11);
    p += 19;
  }
  if (ok && (flags & kFlagDomain)) {
    CoopDomain& d = m.domain;
    m.has_domain = true;
    d.dt_us = wire::i32(p);
    d.span_us = wire::u32(p + 4);
    d.status = static_cast<SolveStatus>(p[8]);
    const bool fits = d.boxes.resize(p[9]);  // check() bounded it by the capacity
    BOUNDLOC_ASSERT(fits);
    p += 10;
    bool read = true;
    for (std::size_t k = 0; k < 6; ++k) read = get_interval(p, d.hull[k]) && read;
    for (std::size_t b = 0; b < d.boxes.size(); ++b)
      for (std::size_t k = 0; k < 3; ++k) read = get_interval(p, d.boxes[b][k]) && read;
    ok = read && coop_domain_ok(d);
    if (!ok) ++bad_domains_;
  }
  if (!ok) {  // structurally valid, checksum good, values impossible: reject whole
    ++counters_.bad_value;
    return;
  }
  ++counters_.frames_ok;
  ++counters_.samples;
  if (is_signed) ++signed_frames_;
  sink.on_coop(m, t_rx_us);
}

}  // namespace boundloc::codec
