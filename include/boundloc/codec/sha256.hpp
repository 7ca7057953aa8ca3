// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// SHA-256 (FIPS 180-4) and HMAC-SHA-256 (RFC 2104), incremental, no heap: MAVLink v2
/// signatures (SHA-256 of key and frame) and the cooperative link's (HMAC-SHA-256).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace boundloc::codec {

/// SHA-256 (FIPS 180-4), incremental, no heap; used for MAVLink 2 message signing.
class Sha256 {
 public:
  Sha256() noexcept { reset(); }
  /// Starts a new digest.
  void reset() noexcept;
  /// Adds bytes; work O(bytes.size()).
  void update(std::span<const std::uint8_t> bytes) noexcept;
  /// Finishes and returns the 32-byte digest; the object must be reset() before reuse.
  [[nodiscard]] std::array<std::uint8_t, 32> finish() noexcept;

 private:
  void block(const std::uint8_t* p) noexcept;
  std::uint32_t h_[8] = {};
  std::uint8_t buf_[64] = {};
  std::size_t n_ = 0;
  std::uint64_t total_ = 0;
};

/// HMAC-SHA-256 (RFC 2104 over SHA-256, the construction RFC 4231 tests), incremental, no heap.
class HmacSha256 {
 public:
  /// Starts a MAC under key (any length; a key over 64 bytes is hashed first, as RFC 2104 says).
  explicit HmacSha256(std::span<const std::uint8_t> key) noexcept;
  /// Adds message bytes; work O(bytes.size()).
  void update(std::span<const std::uint8_t> bytes) noexcept { inner_.update(bytes); }
  /// Finishes and returns the 32-byte MAC; the object is then used up.
  [[nodiscard]] std::array<std::uint8_t, 32> finish() noexcept;

 private:
  std::uint8_t opad_key_[64] = {};
  Sha256 inner_;
};

}  // namespace boundloc::codec
