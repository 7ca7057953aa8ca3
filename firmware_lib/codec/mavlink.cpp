// SPDX-License-Identifier: Apache-2.0
#include "boundloc/codec/mavlink.hpp"

#include <cmath>
#include <cstring>
#include <numbers>

#include "boundloc/codec/checksum.hpp"
#include "boundloc/codec/sample_header.hpp"
#include "boundloc/codec/sha256.hpp"
#include "boundloc/codec/wire.hpp"

namespace boundloc::codec {
namespace {

constexpr MavMessageInfo kInfo[] = {
    {mavmsg::kHeartbeat, 50, 9, 9},
    {mavmsg::kSystemTime, 137, 12, 12},
    {mavmsg::kAttitude, 39, 28, 28},
    {mavmsg::kLocalPositionNed, 185, 28, 28},
    {mavmsg::kCommandLong, 152, 33, 33},
    {mavmsg::kCommandAck, 143, 3, 10},
    {mavmsg::kVisionPositionEstimate, 158, 32, 117},
    {mavmsg::kTimesync, 34, 16, 18},
    {mavmsg::kDistanceSensor, 85, 14, 39},
    {mavmsg::kAltitude, 47, 32, 32},
    {mavmsg::kOdometry, 91, 230, 233},
};

constexpr std::size_t kV2Header = 10;
constexpr std::size_t kV1Header = 6;
// One float ulp at pi (2^-22): bounds the wire rounding of any angle in [-pi, pi].
constexpr double kFloatAngleQuant = 2.384185791015625e-07;
constexpr double kAngleTol = 1e-6;

std::uint16_t frame_crc(std::span<const std::uint8_t> covered, std::uint8_t extra) noexcept {
  return crc16_accumulate(extra, crc16(covered));
}

std::array<std::uint8_t, 6> signature_of(const std::array<std::uint8_t, 32>& key,
                                         std::span<const std::uint8_t> signed_part) noexcept {
  Sha256 h;
  h.update(key);
  h.update(signed_part);
  const auto d = h.finish();
  std::array<std::uint8_t, 6> s{};
  std::memcpy(s.data(), d.data(), 6);
  return s;
}

double wrap_pi(double a) noexcept {
  // Inputs are bounded (|a| <= 2 pi + |h0|), so one or two steps suffice.
  for (int i = 0; i < 4 && a > std::numbers::pi; ++i) a -= 2.0 * std::numbers::pi;
  for (int i = 0; i < 4 && a < -std::numbers::pi; ++i) a += 2.0 * std::numbers::pi;
  return a;
}

double float_quant(double v) noexcept { return std::ldexp(std::max(std::fabs(v), 1.0), -23); }

}  // namespace

const MavMessageInfo* mav_message_info(std::uint32_t msgid) noexcept {
  for (const MavMessageInfo& i : kInfo)
    if (i.msgid == msgid) return &i;
  return nullptr;
}

bool MavlinkDecoder::known_header_at(std::span<const std::uint8_t> buf, std::size_t pos) const noexcept {
  const std::uint8_t b = buf[pos];
  if (b == 0xFD) {
    if (pos + kV2Header > buf.size()) return true;  // cannot rule it out
    if (buf[pos + 2] & ~0x01u) return false;
    const MavMessageInfo* i = mav_message_info(wire::u24(&buf[pos + 7]));
    return i != nullptr && buf[pos + 1] >= 1 && buf[pos + 1] <= i->max_len;
  }
  if (b == 0xFE && cfg_.accept_v1) {
    if (pos + kV1Header > buf.size()) return true;
    const MavMessageInfo* i = mav_message_info(buf[pos + 5]);
    return i != nullptr && buf[pos + 1] == i->min_len;
  }
  return false;
}

Verdict MavlinkDecoder::check(std::span<const std::uint8_t> buf) noexcept {
  const bool v2 = buf[0] == 0xFD;
  std::size_t total = 0;
  std::size_t crc_at = 0;
  const MavMessageInfo* info = nullptr;
  bool is_signed = false;
  if (v2) {
    if (buf.size() < 3) return Verdict::need_more();
    if (buf[2] & ~0x01u) return Verdict::bad(DropReason::BadHeader);  // unknown incompat flag
    if (buf.size() < kV2Header) return Verdict::need_more();
    const std::size_t len = buf[1];
    is_signed = (buf[2] & 0x01u) != 0;
    info = mav_message_info(wire::u24(&buf[7]));
    if (info != nullptr && (len == 0 || len > info->max_len)) return Verdict::bad(DropReason::BadLength);
    crc_at = kV2Header + len;
    total = crc_at + 2 + (is_signed ? kMavSignatureLen : 0);
  } else {
    if (buf.size() < kV1Header) return Verdict::need_more();
    const std::size_t len = buf[1];
    info = mav_message_info(buf[5]);
    if (info != nullptr && len != info->min_len) return Verdict::bad(DropReason::BadLength);
    crc_at = kV1Header + len;
    total = crc_at + 2;
  }
  if (buf.size() < total) return Verdict::need_more();
  if (info == nullptr) {
    // Cannot be CRC-checked: skip it whole only if no known frame could start inside.
    for (std::size_t p = 1; p < total; ++p)
      if (known_header_at(buf.first(total), p)) return Verdict::bad(DropReason::BadHeader);
    return Verdict::frame(total);
  }
  const std::uint16_t crc = frame_crc(buf.subspan(1, crc_at - 1), info->crc_extra);
  if (crc != wire::u16(&buf[crc_at])) return Verdict::bad(DropReason::BadChecksum);
  if (v2 && cfg_.has_key) {
    if (is_signed) {
      const auto sig = signature_of(cfg_.key, buf.first(total - 6));
      if (std::memcmp(sig.data(), &buf[total - 6], 6) != 0) {
        ++bad_signature_;
        return Verdict::bad(DropReason::BadChecksum);
      }
    } else if (cfg_.require_signature) {
      ++bad_signature_;
      return Verdict::bad(DropReason::BadHeader);
    }
  }
  if (!v2 && cfg_.has_key && cfg_.require_signature) {  // MAVLink 1 cannot be signed
    ++bad_signature_;
    return Verdict::bad(DropReason::BadHeader);
  }
  return Verdict::frame(total);
}

void MavlinkDecoder::on_frame(std::span<const std::uint8_t> f, std::uint64_t t_rx_us, MavlinkSink& sink) noexcept {
  const bool v2 = f[0] == 0xFD;
  MavFrame& m = frame_;
  m.version = v2 ? 2 : 1;
  m.wire_len = f[1];
  if (v2) {
    m.is_signed = (f[2] & 0x01u) != 0;
    m.seq = f[4];
    m.sysid = f[5];
    m.compid = f[6];
    m.msgid = wire::u24(&f[7]);
  } else {
    m.is_signed = false;
    m.seq = f[2];
    m.sysid = f[3];
    m.compid = f[4];
    m.msgid = f[5];
  }
  const MavMessageInfo* info = mav_message_info(m.msgid);
  if (info == nullptr) {
    ++unknown_msgid_;
    ++counters_.frames_ignored;
    return;
  }
  m.signature_verified = m.is_signed && cfg_.has_key;
  if (m.is_signed) {
    const std::size_t s = f.size() - kMavSignatureLen;
    m.link_id = f[s];
    m.sig_timestamp = wire::u32(&f[s + 1]) | (static_cast<std::uint64_t>(wire::u16(&f[s + 5])) << 32);
  } else {
    m.link_id = 0;
    m.sig_timestamp = 0;
  }
  // The signature was checked in check(): only authentic frames reach the stream table.
  if (m.signature_verified &&
      streams_.accept(m.sysid, m.compid, m.link_id, m.sig_timestamp) != StreamVerdict::Accepted) {
    ++replayed_;
    ++counters_.frames_ignored;
    return;
  }
  ++counters_.frames_ok;
  if (!v2) ++v1_frames_;
  if (m.is_signed) ++signed_frames_;
  m.payload.fill(0);
  std::memcpy(m.payload.data(), &f[v2 ? kV2Header : kV1Header], m.wire_len);
  sink.on_frame(m);
  emit(m, t_rx_us, sink);
}

void MavlinkDecoder::emit(const MavFrame& f, std::uint64_t t_rx_us, MavlinkSink& sink) noexcept {
  if (f.msgid == mavmsg::kHeartbeat) {
    sink.on_heartbeat(f, unpack_heartbeat(f));
    ++counters_.samples;
    return;
  }
  const bool from_autopilot = (cfg_.autopilot_sysid == 0 || f.sysid == cfg_.autopilot_sysid) &&
                              (cfg_.autopilot_compid == 0 || f.compid == cfg_.autopilot_compid);
  if (!from_autopilot) return;
  if (f.msgid == mavmsg::kAttitude) {
    const MavAttitude a = unpack_attitude(f);
    const double r = a.roll, p = a.pitch, y = a.yaw;
    if (!std::isfinite(r) || !std::isfinite(p) || !std::isfinite(y) || std::fabs(r) > std::numbers::pi + kAngleTol ||
        std::fabs(p) > std::numbers::pi / 2 + kAngleTol || std::fabs(y) > std::numbers::pi + kAngleTol) {
      ++counters_.bad_value;
      return;
    }
    hal::AttitudeSample s = make_sample<hal::AttitudeSample>(t_rx_us, cfg_.source, kFloatAngleQuant,
                                                             static_cast<std::uint64_t>(a.time_boot_ms) * 1000u);
    s.roll_rad = r;
    s.pitch_rad = -p;
    s.yaw_rad = wrap_pi(cfg_.heading_offset_rad - y);
    ++counters_.samples;
    sink.on_attitude(s);
  } else if (f.msgid == mavmsg::kDistanceSensor) {
    const MavDistanceSensor d = unpack_distance_sensor(f);
    if (d.orientation != 25) return;  // only a downward sensor gives altitude
    if (d.current_distance == 0 || d.current_distance < d.min_distance || d.current_distance > d.max_distance ||
        d.signal_quality == 1) {
      ++counters_.no_measurement;
      return;
    }
    hal::AltitudeSample s = make_sample<hal::AltitudeSample>(t_rx_us, cfg_.source, 0.005,
                                                             static_cast<std::uint64_t>(d.time_boot_ms) * 1000u);
    s.kind = hal::AltitudeKind::RangeDown;
    s.altitude_m = d.current_distance / 100.0;
    ++counters_.samples;
    sink.on_altitude(s);
  } else if (f.msgid == mavmsg::kAltitude) {
    const MavAltitude a = unpack_altitude(f);
    auto put = [&](hal::AltitudeKind kind, float v) noexcept {
      if (std::isnan(v)) {
        ++counters_.no_measurement;
        return;
      }
      if (!std::isfinite(v) || std::fabs(v) > 1e5f) {
        ++counters_.bad_value;
        return;
      }
      hal::AltitudeSample s = make_sample<hal::AltitudeSample>(t_rx_us, cfg_.source, float_quant(v), a.time_usec);
      s.kind = kind;
      s.altitude_m = v;
      ++counters_.samples;
      sink.on_altitude(s);
    };
    put(hal::AltitudeKind::LocalUp, a.altitude_local);
    put(hal::AltitudeKind::Relative, a.altitude_relative);
    if (a.bottom_clearance >= 0.0f) put(hal::AltitudeKind::GroundClearance, a.bottom_clearance);
  }
}

// ---- payloads ----

std::size_t pack(const MavHeartbeat& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept {
  std::fill(p.begin(), p.end(), std::uint8_t{0});
  wire::put_u32(&p[0], m.custom_mode);
  p[4] = m.type;
  p[5] = m.autopilot;
  p[6] = m.base_mode;
  p[7] = m.system_status;
  p[8] = m.mavlink_version;
  return 9;
}
std::size_t pack(const MavAttitude& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept {
  std::fill(p.begin(), p.end(), std::uint8_t{0});
  wire::put_u32(&p[0], m.time_boot_ms);
  wire::put_f32(&p[4], m.roll);
  wire::put_f32(&p[8], m.pitch);
  wire::put_f32(&p[12], m.yaw);
  wire::put_f32(&p[16], m.rollspeed);
  wire::put_f32(&p[20], m.pitchspeed);
  wire::put_f32(&p[24], m.yawspeed);
  return 28;
}
std::size_t pack(const MavDistanceSensor& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept {
  std::fill(p.begin(), p.end(), std::uint8_t{0});
  wire::put_u32(&p[0], m.time_boot_ms);
  wire::put_u16(&p[4], m.min_distance);
  wire::put_u16(&p[6], m.max_distance);
  wire::put_u16(&p[8], m.current_distance);
  p[10] = m.type;
  p[11] = m.id;
  p[12] = m.orientation;
  p[13] = m.covariance;
  wire::put_f32(&p[14], m.horizontal_fov);
  wire::put_f32(&p[18], m.vertical_fov);
  for (std::size_t i = 0; i < 4; ++i) wire::put_f32(&p[22 + 4 * i], m.quaternion[i]);
  p[38] = m.signal_quality;
  return 39;
}
std::size_t pack(const MavAltitude& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept {
  std::fill(p.begin(), p.end(), std::uint8_t{0});
  wire::put_u64(&p[0], m.time_usec);
  wire::put_f32(&p[8], m.altitude_monotonic);
  wire::put_f32(&p[12], m.altitude_amsl);
  wire::put_f32(&p[16], m.altitude_local);
  wire::put_f32(&p[20], m.altitude_relative);
  wire::put_f32(&p[24], m.altitude_terrain);
  wire::put_f32(&p[28], m.bottom_clearance);
  return 32;
}
std::size_t pack(const MavVisionPositionEstimate& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept {
  std::fill(p.begin(), p.end(), std::uint8_t{0});
  wire::put_u64(&p[0], m.usec);
  wire::put_f32(&p[8], m.x);
  wire::put_f32(&p[12], m.y);
  wire::put_f32(&p[16], m.z);
  wire::put_f32(&p[20], m.roll);
  wire::put_f32(&p[24], m.pitch);
  wire::put_f32(&p[28], m.yaw);
  for (std::size_t i = 0; i < 21; ++i) wire::put_f32(&p[32 + 4 * i], m.covariance[i]);
  p[116] = m.reset_counter;
  return 117;
}

std::size_t pack(const MavOdometry& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept {
  std::fill(p.begin(), p.end(), std::uint8_t{0});
  wire::put_u64(&p[0], m.time_usec);
  wire::put_f32(&p[8], m.x);
  wire::put_f32(&p[12], m.y);
  wire::put_f32(&p[16], m.z);
  for (std::size_t i = 0; i < 4; ++i) wire::put_f32(&p[20 + 4 * i], m.q[i]);
  wire::put_f32(&p[36], m.vx);
  wire::put_f32(&p[40], m.vy);
  wire::put_f32(&p[44], m.vz);
  wire::put_f32(&p[48], m.rollspeed);
  wire::put_f32(&p[52], m.pitchspeed);
  wire::put_f32(&p[56], m.yawspeed);
  for (std::size_t i = 0; i < 21; ++i) wire::put_f32(&p[60 + 4 * i], m.pose_covariance[i]);
  for (std::size_t i = 0; i < 21; ++i) wire::put_f32(&p[144 + 4 * i], m.velocity_covariance[i]);
  p[228] = m.frame_id;
  p[229] = m.child_frame_id;
  p[230] = m.reset_counter;
  p[231] = m.estimator_type;
  p[232] = static_cast<std::uint8_t>(m.quality);
  return 233;
}

MavOdometry unpack_odometry(const MavFrame& f) noexcept {
  const std::uint8_t* p = f.payload.data();
  MavOdometry m;
  m.time_usec = wire::u64(&p[0]);
  m.x = wire::f32(&p[8]);
  m.y = wire::f32(&p[12]);
  m.z = wire::f32(&p[16]);
  for (std::size_t i = 0; i < 4; ++i) m.q[i] = wire::f32(&p[20 + 4 * i]);
  m.vx = wire::f32(&p[36]);
  m.vy = wire::f32(&p[40]);
  m.vz = wire::f32(&p[44]);
  m.rollspeed = wire::f32(&p[48]);
  m.pitchspeed = wire::f32(&p[52]);
  m.yawspeed = wire::f32(&p[56]);
  for (std::size_t i = 0; i < 21; ++i) m.pose_covariance[i] = wire::f32(&p[60 + 4 * i]);
  for (std::size_t i = 0; i < 21; ++i) m.velocity_covariance[i] = wire::f32(&p[144 + 4 * i]);
  m.frame_id = p[228];
  m.child_frame_id = p[229];
  m.reset_counter = p[230];
  m.estimator_type = p[231];
  m.quality = static_cast<std::int8_t>(p[232]);
  return m;
}

MavHeartbeat unpack_heartbeat(const MavFrame& f) noexcept {
  const std::uint8_t* p = f.payload.data();
  return {wire::u32(&p[0]), p[4], p[5], p[6], p[7], p[8]};
}
MavAttitude unpack_attitude(const MavFrame& f) noexcept {
  const std::uint8_t* p = f.payload.data();
  return {wire::u32(&p[0]),  wire::f32(&p[4]),  wire::f32(&p[8]), wire::f32(&p[12]),
          wire::f32(&p[16]), wire::f32(&p[20]), wire::f32(&p[24])};
}
MavDistanceSensor unpack_distance_sensor(const MavFrame& f) noexcept {
  const std::uint8_t* p = f.payload.data();
  MavDistanceSensor d;
  d.time_boot_ms = wire::u32(&p[0]);
  d.min_distance = wire::u16(&p[4]);
  d.max_distance = wire::u16(&p[6]);
  d.current_distance = wire::u16(&p[8]);
  d.type = p[10];
  d.id = p[11];
  d.orientation = p[12];
  d.covariance = p[13];
  d.horizontal_fov = wire::f32(&p[14]);
  d.vertical_fov = wire::f32(&p[18]);
  for (std::size_t i = 0; i < 4; ++i) d.quaternion[i] = wire::f32(&p[22 + 4 * i]);
  d.signal_quality = p[38];
  return d;
}
MavAltitude unpack_altitude(const MavFrame& f) noexcept {
  const std::uint8_t* p = f.payload.data();
  return {wire::u64(&p[0]),  wire::f32(&p[8]),  wire::f32(&p[12]), wire::f32(&p[16]),
          wire::f32(&p[20]), wire::f32(&p[24]), wire::f32(&p[28])};
}
MavVisionPositionEstimate unpack_vision_position_estimate(const MavFrame& f) noexcept {
  const std::uint8_t* p = f.payload.data();
  MavVisionPositionEstimate v;
  v.usec = wire::u64(&p[0]);
  v.x = wire::f32(&p[8]);
  v.y = wire::f32(&p[12]);
  v.z = wire::f32(&p[16]);
  v.roll = wire::f32(&p[20]);
  v.pitch = wire::f32(&p[24]);
  v.yaw = wire::f32(&p[28]);
  for (std::size_t i = 0; i < 21; ++i) v.covariance[i] = wire::f32(&p[32 + 4 * i]);
  v.reset_counter = p[116];
  return v;
}

// ---- framing (encode) ----

namespace {
std::size_t encode_v2_impl(std::uint32_t msgid, std::span<const std::uint8_t> payload, const MavHeader& h,
                           const MavSigning* sign, std::span<std::uint8_t> out) noexcept {
  const MavMessageInfo* info = mav_message_info(msgid);
  if (info == nullptr) return 0;
  std::size_t len = std::min<std::size_t>(payload.size(), info->max_len);
  while (len > 1 && payload[len - 1] == 0) --len;  // trailing-zero truncation, keep one byte
  if (len == 0) len = 1;
  const std::size_t total = kV2Header + len + 2 + (sign ? kMavSignatureLen : 0);
  if (out.size() < total) return 0;
  std::uint8_t* o = out.data();
  o[0] = 0xFD;
  o[1] = static_cast<std::uint8_t>(len);
  o[2] = sign ? 0x01 : 0x00;
  o[3] = 0;
  o[4] = h.seq;
  o[5] = h.sysid;
  o[6] = h.compid;
  wire::put_u24(&o[7], msgid);
  for (std::size_t i = 0; i < len; ++i) o[kV2Header + i] = i < payload.size() ? payload[i] : 0;
  wire::put_u16(&o[kV2Header + len],
                frame_crc(std::span<const std::uint8_t>(o + 1, kV2Header - 1 + len), info->crc_extra));
  if (sign) {
    std::uint8_t* s = &o[kV2Header + len + 2];
    s[0] = sign->link_id;
    wire::put_u32(&s[1], static_cast<std::uint32_t>(sign->timestamp));
    wire::put_u16(&s[5], static_cast<std::uint16_t>(sign->timestamp >> 32));
    const auto sig = signature_of(sign->key, std::span<const std::uint8_t>(o, total - 6));
    std::memcpy(&s[7], sig.data(), 6);
  }
  return total;
}
}  // namespace

std::size_t encode_mav_v2(std::uint32_t msgid, std::span<const std::uint8_t> payload, const MavHeader& h,
                          std::span<std::uint8_t> out) noexcept {
  return encode_v2_impl(msgid, payload, h, nullptr, out);
}
std::size_t encode_mav_v2_signed(std::uint32_t msgid, std::span<const std::uint8_t> payload, const MavHeader& h,
                                 const MavSigning& s, std::span<std::uint8_t> out) noexcept {
  return encode_v2_impl(msgid, payload, h, &s, out);
}
std::size_t encode_mav_v1(std::uint32_t msgid, std::span<const std::uint8_t> payload, const MavHeader& h,
                          std::span<std::uint8_t> out) noexcept {
  const MavMessageInfo* info = mav_message_info(msgid);
  if (info == nullptr || msgid > 255) return 0;
  const std::size_t len = info->min_len;
  const std::size_t total = kV1Header + len + 2;
  if (out.size() < total) return 0;
  std::uint8_t* o = out.data();
  o[0] = 0xFE;
  o[1] = static_cast<std::uint8_t>(len);
  o[2] = h.seq;
  o[3] = h.sysid;
  o[4] = h.compid;
  o[5] = static_cast<std::uint8_t>(msgid);
  for (std::size_t i = 0; i < len; ++i) o[kV1Header + i] = i < payload.size() ? payload[i] : 0;
  wire::put_u16(&o[kV1Header + len],
                frame_crc(std::span<const std::uint8_t>(o + 1, kV1Header - 1 + len), info->crc_extra));
  return total;
}

MavVisionPositionEstimate vision_position_from_domain(std::span<const Interval, 6> hull_w, std::uint64_t usec,
                                                      std::uint8_t reset_counter) noexcept {
  MavVisionPositionEstimate v;
  v.usec = usec;
  v.reset_counter = reset_counter;
  bool bounded = true;
  for (const Interval& i : hull_w) bounded = bounded && !i.is_empty() && !i.is_unbounded();
  auto mid = [](const Interval& i) noexcept { return (i.is_empty() || i.is_unbounded()) ? 0.0 : i.mid(); };
  // W (x North, y West, z Up) to NED: n = x, e = -y, d = -z; roll, -pitch, -yaw.
  v.x = static_cast<float>(mid(hull_w[0]));
  v.y = static_cast<float>(-mid(hull_w[1]));
  v.z = static_cast<float>(-mid(hull_w[2]));
  v.roll = static_cast<float>(mid(hull_w[3]));
  v.pitch = static_cast<float>(-mid(hull_w[4]));
  v.yaw = static_cast<float>(wrap_pi(-mid(hull_w[5])));
  v.covariance.fill(0.0f);
  if (!bounded) {
    v.covariance[0] = std::numeric_limits<float>::quiet_NaN();
    return v;
  }
  constexpr std::size_t kDiag[6] = {0, 6, 11, 15, 18, 20};
  for (std::size_t k = 0; k < 6; ++k) {
    const double w = hull_w[k].diam();
    v.covariance[kDiag[k]] = static_cast<float>(w * w / 12.0);
  }
  return v;
}

namespace {
// A double rounded up to a float (variances must not shrink on the wire).
float float_up(double v) noexcept {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}
// The diagonal of the 21-element upper triangle from the containing variances (NaN first when unknown).
void put_variances(const Integrity& in, std::array<float, 21>& cov) noexcept {
  cov.fill(0.0f);
  const std::array<double, 6> v = containing_variances(in);
  bool known = !in.empty;
  for (double x : v) known = known && std::isfinite(x);
  if (!known) {
    cov[0] = std::numeric_limits<float>::quiet_NaN();
    return;
  }
  constexpr std::size_t kDiag[6] = {0, 6, 11, 15, 18, 20};
  for (std::size_t k = 0; k < 6; ++k) cov[kDiag[k]] = float_up(v[k]);
}
}  // namespace

MavVisionPositionEstimate vision_position_from_integrity(const Pose& est_w, const Integrity& in, std::uint64_t usec,
                                                         std::uint8_t reset_counter) noexcept {
  MavVisionPositionEstimate v;
  v.usec = usec;
  v.reset_counter = reset_counter;
  // W (x North, y West, z Up) to NED: n = x, e = -y, d = -z; roll, -pitch, -yaw.
  v.x = static_cast<float>(est_w[0]);
  v.y = static_cast<float>(-est_w[1]);
  v.z = static_cast<float>(-est_w[2]);
  v.roll = static_cast<float>(est_w[3]);
  v.pitch = static_cast<float>(-est_w[4]);
  v.yaw = static_cast<float>(wrap_pi(-est_w[5]));
  put_variances(in, v.covariance);
  return v;
}

MavOdometry odometry_from_integrity(const Pose& est_w, const Integrity& in, std::uint64_t usec,
                                    std::uint8_t reset_counter) noexcept {
  const MavVisionPositionEstimate v = vision_position_from_integrity(est_w, in, usec, reset_counter);
  MavOdometry o;
  o.time_usec = usec;
  o.x = v.x;
  o.y = v.y;
  o.z = v.z;
  const double r = static_cast<double>(v.roll) / 2.0, p = static_cast<double>(v.pitch) / 2.0,
               y = static_cast<double>(v.yaw) / 2.0;
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p), cy = std::cos(y),
               sy = std::sin(y);
  o.q = {static_cast<float>(cr * cp * cy + sr * sp * sy), static_cast<float>(sr * cp * cy - cr * sp * sy),
         static_cast<float>(cr * sp * cy + sr * cp * sy), static_cast<float>(cr * cp * sy - sr * sp * cy)};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  o.vx = o.vy = o.vz = o.rollspeed = o.pitchspeed = o.yawspeed = nan;
  o.pose_covariance = v.covariance;
  o.velocity_covariance.fill(0.0f);
  o.velocity_covariance[0] = nan;
  o.frame_id = 20;
  o.child_frame_id = 12;
  o.reset_counter = reset_counter;
  o.estimator_type = 2;
  o.quality = in.empty || in.flag ? std::int8_t{-1} : in.quality;
  return o;
}

}  // namespace boundloc::codec
