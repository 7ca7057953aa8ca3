// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Checksums of the wire protocols (PROTOCOLS.md): 8-bit sum (LinkTrack, Benewake),
/// CRC-16/MCRF4XX (MAVLink, cooperative message).
#include <cstddef>
#include <cstdint>
#include <span>

namespace boundloc::codec {

/// Sum of the bytes modulo 256.
[[nodiscard]] constexpr std::uint8_t sum8(std::span<const std::uint8_t> bytes) noexcept {
  std::uint32_t s = 0;
  for (std::uint8_t b : bytes) s += b;
  return static_cast<std::uint8_t>(s & 0xFFu);
}

/// Initial value of CRC-16/MCRF4XX.
inline constexpr std::uint16_t kCrc16Init = 0xFFFF;

/// One byte into CRC-16/MCRF4XX (poly 0x1021 reflected, init 0xFFFF, no final xor).
[[nodiscard]] constexpr std::uint16_t crc16_accumulate(std::uint8_t b, std::uint16_t crc) noexcept {
  std::uint8_t t = static_cast<std::uint8_t>(b ^ static_cast<std::uint8_t>(crc & 0xFFu));
  t = static_cast<std::uint8_t>(t ^ static_cast<std::uint8_t>(t << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (static_cast<unsigned>(t) << 8) ^ (static_cast<unsigned>(t) << 3) ^
                                    (static_cast<unsigned>(t) >> 4));
}

/// CRC-16/MCRF4XX over bytes, starting from crc.
[[nodiscard]] constexpr std::uint16_t crc16(std::span<const std::uint8_t> bytes,
                                            std::uint16_t crc = kCrc16Init) noexcept {
  for (std::uint8_t b : bytes) crc = crc16_accumulate(b, crc);
  return crc;
}

}  // namespace boundloc::codec
