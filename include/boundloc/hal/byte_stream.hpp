// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Byte stream from one device (serial port, pseudo-terminal, socket, replay).
/// The HAL moves bytes and time; it never parses.
#include <cstddef>
#include <cstdint>
#include <span>

namespace boundloc::hal {

/// Outcome of one stream operation.
enum class IoStatus : std::uint8_t {
  Ok,            ///< at least one byte moved
  Timeout,       ///< nothing moved before the timeout (not an error)
  Disconnected,  ///< the device is gone; the implementation keeps trying to reopen it
  Error,         ///< any other failure (bad configuration, I/O error)
};

/// Non-blocking (bounded-wait) byte stream. Implementations: platform::PosixSerialPort,
/// test and simulator streams.
class ByteStream {
 public:
  virtual ~ByteStream() = default;
  /// Copies up to buf.size() pending bytes into buf, waiting at most timeout_ms for the
  /// first one; n_read is the count copied, t_rx_us the monotonic time (µs) at which all
  /// of them had arrived (the time of the read). Returns Ok only when n_read > 0.
  [[nodiscard]] virtual IoStatus read(std::span<std::uint8_t> buf, std::size_t& n_read, std::uint64_t& t_rx_us,
                                      std::uint32_t timeout_ms) noexcept = 0;
  /// Writes up to bytes.size() bytes, waiting at most timeout_ms for room; n_written
  /// is the count accepted by the device.
  [[nodiscard]] virtual IoStatus write(std::span<const std::uint8_t> bytes, std::size_t& n_written,
                                       std::uint32_t timeout_ms) noexcept = 0;
  /// True while the device is open.
  [[nodiscard]] virtual bool is_connected() const noexcept = 0;
};

}  // namespace boundloc::hal
