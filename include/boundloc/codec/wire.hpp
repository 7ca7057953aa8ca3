// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Little-endian field access on byte buffers (no alignment assumptions).
#include <bit>
#include <cstdint>
#include <cstring>

namespace boundloc::codec::wire {

/// Unsigned 16-bit little-endian value at p (2 bytes).
[[nodiscard]] constexpr std::uint16_t u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
/// Unsigned 24-bit little-endian value at p (3 bytes).
[[nodiscard]] constexpr std::uint32_t u24(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16);
}
/// Signed 24-bit two's complement (sign-extends bit 23).
[[nodiscard]] constexpr std::int32_t i24(const std::uint8_t* p) noexcept {
  const std::uint32_t v = u24(p);
  return (v & 0x800000u) ? static_cast<std::int32_t>(v | 0xFF000000u) : static_cast<std::int32_t>(v);
}
/// Unsigned 32-bit little-endian value at p (4 bytes).
[[nodiscard]] constexpr std::uint32_t u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
/// Signed 32-bit two's complement little-endian value at p (4 bytes).
[[nodiscard]] constexpr std::int32_t i32(const std::uint8_t* p) noexcept { return static_cast<std::int32_t>(u32(p)); }
/// Unsigned 64-bit little-endian value at p (8 bytes).
[[nodiscard]] constexpr std::uint64_t u64(const std::uint8_t* p) noexcept {
  return static_cast<std::uint64_t>(u32(p)) | (static_cast<std::uint64_t>(u32(p + 4)) << 32);
}
/// IEEE 754 binary32 little-endian value at p (4 bytes).
[[nodiscard]] inline float f32(const std::uint8_t* p) noexcept { return std::bit_cast<float>(u32(p)); }

/// Writes v at p, 16-bit little-endian (2 bytes).
constexpr void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
/// Writes the low 24 bits of v at p, little-endian (3 bytes).
constexpr void put_u24(std::uint8_t* p, std::uint32_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
  p[2] = static_cast<std::uint8_t>(v >> 16);
}
/// Writes v (in [-2^23, 2^23)) at p as 24-bit two's complement, little-endian (3 bytes).
constexpr void put_i24(std::uint8_t* p, std::int32_t v) noexcept { put_u24(p, static_cast<std::uint32_t>(v)); }
/// Writes v at p, 32-bit little-endian (4 bytes).
constexpr void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  put_u16(p, static_cast<std::uint16_t>(v));
  put_u16(p + 2, static_cast<std::uint16_t>(v >> 16));
}
/// Writes v at p, 32-bit two's complement little-endian (4 bytes).
constexpr void put_i32(std::uint8_t* p, std::int32_t v) noexcept { put_u32(p, static_cast<std::uint32_t>(v)); }
/// Writes v at p, 64-bit little-endian (8 bytes).
constexpr void put_u64(std::uint8_t* p, std::uint64_t v) noexcept {
  put_u32(p, static_cast<std::uint32_t>(v));
  put_u32(p + 4, static_cast<std::uint32_t>(v >> 32));
}
/// Writes v at p as IEEE 754 binary32, little-endian (4 bytes).
inline void put_f32(std::uint8_t* p, float v) noexcept { put_u32(p, std::bit_cast<std::uint32_t>(v)); }

}  // namespace boundloc::codec::wire
