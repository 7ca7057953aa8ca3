// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The header fields (hal::SampleHeader) that every codec fills the same way in a decoded sample
/// (hal/samples.hpp): the arrival time, the source, the wire rounding bound and, where
/// the protocol has one, the device's own time stamp. A codec knows only the arrival,
/// so the capture time t_sample_us is set to t_rx_us, an upper bound (the assembler
/// subtracts the configured transport latency). Flight code: constexpr, noexcept, no
/// heap.
#include <concepts>
#include <cstdint>

#include "boundloc/hal/samples.hpp"

namespace boundloc::codec {

/// Sample types whose rounding bound is `quant_m` (metres) or `quant_rad` (radians).
template <class S>
concept QuantizedSample = std::derived_from<S, hal::SampleHeader> &&(
    requires(S s) { s.quant_m; } || requires(S s) { s.quant_rad; });

/// Sample types that carry the device's own time stamp `device_time_us`.
template <class S>
concept DeviceTimedSample = QuantizedSample<S> && requires(S s) {
  s.device_time_us;
};

/// A default sample of type S with its header filled: t_sample_us = t_rx_us = the
/// arrival time t_rx_us (µs of the host clock), source, and the rounding bound quant
/// (quant_m or quant_rad, whichever S has). device_time_us, where S has it, stays 0
/// (the protocol has none). The caller fills the measurement fields.
template <QuantizedSample S>
[[nodiscard]] constexpr S make_sample(std::uint64_t t_rx_us, hal::SourceId source, double quant) noexcept {
  S s{};
  s.t_sample_us = t_rx_us;
  s.t_rx_us = t_rx_us;
  s.source = source;
  if constexpr (requires { s.quant_rad; }) {
    s.quant_rad = quant;
  } else {
    s.quant_m = quant;
  }
  return s;
}

/// As make_sample(t_rx_us, source, quant), and device_time_us (the device's own time
/// stamp, µs) for the sample types that carry one.
template <DeviceTimedSample S>
[[nodiscard]] constexpr S make_sample(std::uint64_t t_rx_us, hal::SourceId source, double quant,
                                      std::uint64_t device_time_us) noexcept {
  S s = make_sample<S>(t_rx_us, source, quant);
  s.device_time_us = device_time_us;
  return s;
}

}  // namespace boundloc::codec
