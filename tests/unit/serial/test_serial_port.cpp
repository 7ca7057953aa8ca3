// SPDX-License-Identifier: Apache-2.0
// The serial port on pseudo-terminals: raw bytes pass unchanged, the real LinkTrack
// driver decodes a device stream, and a device that disappears and comes back (the
// path re-pointed to a new pty, as udev does for a replugged USB adapter) is reopened
// without restarting.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <vector>

#include "boundloc/codec/nlink.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/platform/serial_port.hpp"

namespace boundloc::platform {
namespace {

struct Ranges : hal::SampleSink {
  void on_range(const hal::RangeSample& s) noexcept override { got.push_back(s); }
  std::vector<hal::RangeSample> got;
};

std::vector<std::uint8_t> nlink_frame(std::uint8_t peer, std::int32_t mm) {
  const codec::NlinkNodeEntry e[1] = {{1, peer, mm, 170, 160}};
  codec::NlinkNodeFrame3 f;
  f.id = 1;
  f.entries = e;
  std::vector<std::uint8_t> out(64);
  out.resize(codec::encode_nlink_node_frame3(f, out));
  return out;
}

// Reads until `want` ranges arrived or ~2 s passed.
void pump(PosixSerialPort& port, codec::NlinkDecoder& dec, Ranges& sink, std::size_t want) {
  std::uint8_t buf[256];
  for (int i = 0; i < 200 && sink.got.size() < want; ++i) {
    std::size_t n = 0;
    std::uint64_t t = 0;
    if (port.read(buf, n, t, 10) == hal::IoStatus::Ok) dec.feed(std::span<const std::uint8_t>(buf, n), t, sink);
  }
}

TEST(SerialPort, RawBytesPassUnchanged) {
  PtyPair pty;
  ASSERT_TRUE(pty.open());
  PosixClock clock;
  PosixSerialPort port(pty.slave_path(), 921600, clock);
  ASSERT_TRUE(port.open());
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i)
    all[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);  // incl. XON/XOFF, CR, LF, ^C
  ASSERT_TRUE(pty.write_all(all.data(), all.size()));
  std::vector<std::uint8_t> got;
  std::uint8_t buf[64];
  for (int i = 0; i < 200 && got.size() < all.size(); ++i) {
    std::size_t n = 0;
    std::uint64_t t = 0;
    if (port.read(buf, n, t, 10) == hal::IoStatus::Ok) got.insert(got.end(), buf, buf + n);
  }
  EXPECT_EQ(got, all);
  // And the other way.
  std::size_t w = 0;
  const std::uint8_t out[3] = {0x11, 0x13, 0x0D};
  ASSERT_EQ(port.write(out, w, 100), hal::IoStatus::Ok);
  EXPECT_EQ(w, 3u);
  std::uint8_t back[3] = {};
  std::size_t r = 0;
  for (int i = 0; i < 100 && r < 3; ++i) {
    const ssize_t k = ::read(pty.master_fd(), back + r, 3 - r);
    if (k > 0) r += static_cast<std::size_t>(k);
    else usleep(1000);
  }
  EXPECT_EQ(std::vector<std::uint8_t>(back, back + 3), std::vector<std::uint8_t>(out, out + 3));
}

TEST(SerialPort, UnsupportedBaudFailsToOpen) {
  PtyPair pty;
  ASSERT_TRUE(pty.open());
  PosixClock clock;
  PosixSerialPort port(pty.slave_path(), 12345, clock);
  EXPECT_FALSE(port.open());
  PosixSerialPort missing("/nonexistent/tty", 115200, clock);
  EXPECT_FALSE(missing.open());
  std::uint8_t b[4];
  std::size_t n = 0;
  std::uint64_t t = 0;
  EXPECT_EQ(missing.read(b, n, t, 1), hal::IoStatus::Disconnected);
}

TEST(SerialPort, ReconnectsAfterTheDeviceComesBack) {
  const auto dir = std::filesystem::temp_directory_path() / ("boundloc-serial-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto link = dir / "uwb";
  PtyPair a;
  ASSERT_TRUE(a.open());
  std::filesystem::create_symlink(a.slave_path(), link);
  PosixClock clock;
  PosixSerialPort port(link.string(), 921600, clock, /*reopen_interval_ms=*/20);
  ASSERT_TRUE(port.open());
  codec::NlinkDecoder dec;
  Ranges sink;
  for (int i = 0; i < 5; ++i) {
    const auto f = nlink_frame(0, 1000 + i);
    ASSERT_TRUE(a.write_all(f.data(), f.size()));
  }
  pump(port, dec, sink, 5);
  ASSERT_EQ(sink.got.size(), 5u);

  // Unplug: the half-sent frame is lost with the device.
  const auto half = nlink_frame(0, 7777);
  ASSERT_TRUE(a.write_all(half.data(), half.size() / 2));
  usleep(20000);
  a.close();
  std::uint8_t buf[64];
  std::size_t n = 0;
  std::uint64_t t = 0;
  hal::IoStatus st = hal::IoStatus::Timeout;
  for (int i = 0; i < 100 && st != hal::IoStatus::Disconnected; ++i) {
    st = port.read(buf, n, t, 10);
    if (st == hal::IoStatus::Ok) dec.feed(std::span<const std::uint8_t>(buf, n), t, sink);
  }
  EXPECT_EQ(st, hal::IoStatus::Disconnected);
  EXPECT_FALSE(port.is_connected());
  EXPECT_EQ(port.disconnects(), 1u);

  // Replug as a new device node behind the same path.
  PtyPair b;
  ASSERT_TRUE(b.open());
  std::filesystem::remove(link);
  std::filesystem::create_symlink(b.slave_path(), link);
  for (int i = 0; i < 100 && !port.is_connected(); ++i) (void)port.read(buf, n, t, 5);
  ASSERT_TRUE(port.is_connected());
  EXPECT_EQ(port.reconnects(), 1u);
  for (int i = 0; i < 5; ++i) {
    const auto f = nlink_frame(2, 2000 + i);
    ASSERT_TRUE(b.write_all(f.data(), f.size()));
  }
  pump(port, dec, sink, 10);
  ASSERT_EQ(sink.got.size(), 10u);  // no false sample from the half frame, every later frame recovered
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(sink.got[5 + static_cast<std::size_t>(i)].to_node, 2u);
    EXPECT_DOUBLE_EQ(sink.got[5 + static_cast<std::size_t>(i)].range_m, (2000 + i) / 1000.0);
  }
  EXPECT_EQ(dec.counters().frames_ok, 10u);  // the half frame (if it was read at all) never became one
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace boundloc::platform
