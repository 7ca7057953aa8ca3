// SPDX-License-Identifier: Apache-2.0
#include "boundloc/codec/benewake.hpp"

#include "boundloc/codec/checksum.hpp"
#include "boundloc/codec/sample_header.hpp"
#include "boundloc/codec/wire.hpp"

namespace boundloc::codec {

Verdict BenewakeDecoder::check(std::span<const std::uint8_t> buf) noexcept {
  if (buf.size() < 2) return Verdict::need_more();
  if (buf[1] != 0x59) return Verdict::bad(DropReason::BadHeader);
  if (buf.size() < kBenewakeFrameLen) return Verdict::need_more();
  return sum8(buf.first(8)) == buf[8] ? Verdict::frame(kBenewakeFrameLen) : Verdict::bad(DropReason::BadChecksum);
}

void BenewakeDecoder::on_frame(std::span<const std::uint8_t> f, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept {
  ++counters_.frames_ok;
  last_.distance_cm = wire::u16(&f[2]);
  last_.strength = wire::u16(&f[4]);
  last_.extra = cfg_.model == BenewakeModel::TfMini ? f[6] : wire::u16(&f[6]);
  const std::uint16_t d = last_.distance_cm;
  if (d == 0 || d >= 0xFFFE || d >= cfg_.max_distance_cm || last_.strength < cfg_.min_strength ||
      last_.strength > cfg_.max_strength) {
    ++counters_.no_measurement;
    return;
  }
  hal::AltitudeSample s = make_sample<hal::AltitudeSample>(t_rx_us, cfg_.source, kBenewakeQuantM);
  s.kind = hal::AltitudeKind::RangeDown;
  s.altitude_m = static_cast<double>(d) / 100.0;
  ++counters_.samples;
  sink.on_altitude(s);
}

std::size_t encode_benewake(const BenewakeFrame& f, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kBenewakeFrameLen) return 0;
  out[0] = 0x59;
  out[1] = 0x59;
  wire::put_u16(&out[2], f.distance_cm);
  wire::put_u16(&out[4], f.strength);
  wire::put_u16(&out[6], f.extra);
  out[8] = sum8(out.first(8));
  return kBenewakeFrameLen;
}

}  // namespace boundloc::codec
