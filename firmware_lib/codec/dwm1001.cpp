// SPDX-License-Identifier: Apache-2.0
#include "boundloc/codec/dwm1001.hpp"

#include "boundloc/codec/sample_header.hpp"
#include "boundloc/codec/wire.hpp"

namespace boundloc::codec {
namespace {
constexpr std::uint8_t kStatus = 0x40, kPosition = 0x41, kUpdRate = 0x45, kCfg = 0x46, kAnchorList = 0x48,
                       kTagRanges = 0x49;
constexpr std::size_t kEntryLen = 20;
}  // namespace

std::uint8_t Dwm1001Decoder::expected_data_type() const noexcept {
  switch (expected_) {
    case DwmRequest::PosGet: return kPosition;
    case DwmRequest::LocGet: return phase_ == Phase::Ranges ? kTagRanges : kPosition;
    case DwmRequest::UpdRateGet: return kUpdRate;
    case DwmRequest::CfgGet: return kCfg;
    default: return 0;  // no data TLV follows the status
  }
}

bool Dwm1001Decoder::is_sync(std::uint8_t b) const noexcept {
  if (b == kStatus) return true;
  if (phase_ == Phase::Status) return false;
  const std::uint8_t t = expected_data_type();
  if (t == 0) return false;
  return b == t || (phase_ == Phase::Ranges && b == kAnchorList);
}

Verdict Dwm1001Decoder::check(std::span<const std::uint8_t> buf) noexcept {
  if (buf.size() < 2) return Verdict::need_more();
  const std::uint8_t type = buf[0];
  const std::size_t len = buf[1];
  if (len > 253) return Verdict::bad(DropReason::BadLength);
  switch (type) {
    case kStatus:
      if (len != 1) return Verdict::bad(DropReason::BadLength);
      if (buf.size() < 3) return Verdict::need_more();
      return buf[2] <= 5 ? Verdict::frame(3) : Verdict::bad(DropReason::BadHeader);
    case kPosition:
      if (len != 13) return Verdict::bad(DropReason::BadLength);
      if (buf.size() < 15) return Verdict::need_more();
      return buf[14] <= 100 ? Verdict::frame(15) : Verdict::bad(DropReason::BadHeader);
    case kTagRanges: {
      if (len < 1) return Verdict::bad(DropReason::BadLength);
      if (buf.size() < 3) return Verdict::need_more();
      const std::size_t cnt = buf[2];
      if (cnt > kDwmMaxAnchors || len != 1 + kEntryLen * cnt) return Verdict::bad(DropReason::BadLength);
      if (buf.size() < 2 + len) return Verdict::need_more();
      for (std::size_t k = 0; k < cnt; ++k) {
        const std::uint8_t* e = &buf[3 + kEntryLen * k];
        if (e[6] > 100 || e[19] > 100) return Verdict::bad(DropReason::BadHeader);
      }
      return Verdict::frame(2 + len);
    }
    case kUpdRate:
      if (len != 4) return Verdict::bad(DropReason::BadLength);
      return buf.size() < 6 ? Verdict::need_more() : Verdict::frame(6);
    case kCfg:
      if (len != 2) return Verdict::bad(DropReason::BadLength);
      return buf.size() < 4 ? Verdict::need_more() : Verdict::frame(4);
    case kAnchorList: return buf.size() < 2 + len ? Verdict::need_more() : Verdict::frame(2 + len);
    default: return Verdict::bad(DropReason::BadHeader);
  }
}

void Dwm1001Decoder::feed(std::span<const std::uint8_t> bytes, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept {
  poll(t_rx_us);
  if (!bytes.empty()) last_rx_us_ = t_rx_us;
  scanner_.feed(*this, bytes, t_rx_us, sink, counters_);
}

void Dwm1001Decoder::poll(std::uint64_t now_us) noexcept {
  const bool partial = scanner_.pending() > 0 || phase_ != Phase::Status;
  if (partial && now_us > last_rx_us_ && now_us - last_rx_us_ > cfg_.timeout_us) {
    if (scanner_.pending() > 0) ++counters_.timeouts;
    scanner_.discard(counters_);
    phase_ = Phase::Status;
  }
}

void Dwm1001Decoder::on_frame(std::span<const std::uint8_t> f, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept {
  ++counters_.frames_ok;
  const std::uint8_t type = f[0];
  if (type == kStatus) {
    last_status_ = f[2];
    if (f[2] != 0) ++status_errors_;
    phase_ = (f[2] == 0 && expected_data_type() != 0) ? Phase::Data : Phase::Status;
    return;
  }
  if (type == kPosition) {
    hal::PositionSample p = make_sample<hal::PositionSample>(t_rx_us, cfg_.source, kDwmQuantM);
    p.x_m = wire::i32(&f[2]) / 1000.0;
    p.y_m = wire::i32(&f[6]) / 1000.0;
    p.z_m = wire::i32(&f[10]) / 1000.0;
    p.quality_pct = f[14];
    ++counters_.samples;
    sink.on_position(p);
    phase_ = expected_ == DwmRequest::LocGet ? Phase::Ranges : Phase::Status;
    return;
  }
  if (type == kTagRanges) {
    const std::size_t cnt = f[2];
    for (std::size_t k = 0; k < cnt; ++k) {
      const std::uint8_t* e = &f[3 + kEntryLen * k];
      const double d_m = wire::u32(&e[2]) / 1000.0;
      if (d_m > cfg_.max_range_m) {
        ++counters_.bad_value;
        continue;
      }
      if (d_m == 0.0) {
        ++counters_.no_measurement;
        continue;
      }
      hal::RangeSample s = make_sample<hal::RangeSample>(t_rx_us, cfg_.source, kDwmQuantM);
      s.from_node = cfg_.self_node;
      s.to_node = wire::u16(&e[0]);
      s.range_m = d_m;
      ++counters_.samples;
      sink.on_range(s);
    }
  } else if (type == kUpdRate) {
    upd_rate_ = wire::u16(&f[2]);
  } else {
    ++counters_.frames_ignored;
  }
  phase_ = Phase::Status;
}

std::size_t encode_dwm_loc_get_response(std::int32_t x_mm, std::int32_t y_mm, std::int32_t z_mm, std::uint8_t quality,
                                        std::span<const DwmAnchorEntry> anchors, std::span<std::uint8_t> out) noexcept {
  const std::size_t cnt = anchors.size();
  const std::size_t len = 3 + 15 + 3 + kEntryLen * cnt;
  if (cnt > kDwmMaxAnchors || out.size() < len) return 0;
  std::uint8_t* p = out.data();
  p[0] = kStatus;
  p[1] = 1;
  p[2] = 0;
  p[3] = kPosition;
  p[4] = 13;
  wire::put_i32(&p[5], x_mm);
  wire::put_i32(&p[9], y_mm);
  wire::put_i32(&p[13], z_mm);
  p[17] = quality;
  p[18] = kTagRanges;
  p[19] = static_cast<std::uint8_t>(1 + kEntryLen * cnt);
  p[20] = static_cast<std::uint8_t>(cnt);
  for (std::size_t k = 0; k < cnt; ++k) {
    std::uint8_t* e = &p[21 + kEntryLen * k];
    const DwmAnchorEntry& a = anchors[k];
    wire::put_u16(&e[0], a.address);
    wire::put_u32(&e[2], a.distance_mm);
    e[6] = a.distance_quality;
    wire::put_i32(&e[7], a.x_mm);
    wire::put_i32(&e[11], a.y_mm);
    wire::put_i32(&e[15], a.z_mm);
    e[19] = a.position_quality;
  }
  return len;
}

}  // namespace boundloc::codec
