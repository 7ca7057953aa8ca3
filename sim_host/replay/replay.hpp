// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Replay of a recording through pseudo-terminals into the real serial drivers
/// (library part of boundloc-replay, reusable by other host tools): every serial
/// channel gets a pty pair; the recorded bytes are written to the master side at
/// their recorded times (or as fast as possible) and read back by a
/// platform::PosixSerialPort on the slave side, then decoded by the codec of the
/// channel's protocol. Decoded samples carry the recorded receive time, so a replay
/// is deterministic whatever its speed.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/frame_scanner.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "mcap.hpp"

namespace boundloc::replay {

/// Receives everything the replay produces.
class ReplayObserver : public codec::MavlinkSink, public codec::CoopSink {
 public:
  void on_coop(const codec::CoopMessage&, std::uint64_t) noexcept override {}
  /// A camera frame (compressed image bytes) at its recorded time.
  virtual void on_camera_frame(const std::string& /*topic*/, std::uint64_t /*t_us*/,
                               const std::vector<std::uint8_t>& /*data*/) {}
  /// A truth message (JSON text) at its recorded time.
  virtual void on_truth(std::uint64_t /*t_us*/, const std::string& /*json*/) {}
  /// Called at each epoch time (multiples of the epoch period from the first message),
  /// after every byte recorded before it has been decoded.
  virtual void on_epoch(std::uint64_t /*t_epoch_us*/) {}
  /// Called before the bytes of a serial message recorded at t_us on `topic` are decoded
  /// (the samples they give follow), so an observer can tell the devices apart.
  virtual void on_serial_message(const std::string& /*topic*/, std::uint64_t /*t_us*/) {}
  /// Called once at the end of a successful run, after the last on_epoch().
  virtual void on_end() {}
};

struct ReplayOptions {
  bool realtime = false;              ///< pace writes at the recorded times (else as fast as possible)
  double speed = 1.0;                 ///< time scale when realtime
  std::uint64_t epoch_period_us = 0;  ///< 0: no epoch callbacks
};

/// Per serial channel: what was replayed and what the driver made of it.
struct DeviceReport {
  std::string name, protocol, topic;
  std::uint32_t baud = 0;
  std::uint64_t messages = 0, bytes_written = 0, bytes_read = 0;
  codec::DecoderCounters counters;
};

class Replayer {
 public:
  Replayer();
  ~Replayer();
  /// Prepares the channels of a parsed recording; false (and err) when a serial channel
  /// is malformed (unknown protocol, bad baud) or the recording breaks a rule that
  /// check_recording() refuses (recording.hpp).
  bool load(const mcap::Reader& rec, std::string& err);
  /// Replays every message; false (and err) on a pty/port failure.
  bool run(const ReplayOptions& opt, ReplayObserver& obs, std::string& err);
  [[nodiscard]] const std::vector<DeviceReport>& devices() const noexcept { return reports_; }

 private:
  struct Device;
  const mcap::Reader* rec_ = nullptr;
  std::vector<std::unique_ptr<Device>> devices_;
  std::vector<DeviceReport> reports_;
};

}  // namespace boundloc::replay
