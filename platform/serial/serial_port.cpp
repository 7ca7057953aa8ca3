// SPDX-License-Identifier: Apache-2.0
#include "boundloc/platform/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <utility>

namespace boundloc::platform {
namespace {

bool baud_to_speed(std::uint32_t baud, speed_t& s) noexcept {
  switch (baud) {
    case 9600: s = B9600; return true;
    case 19200: s = B19200; return true;
    case 38400: s = B38400; return true;
    case 57600: s = B57600; return true;
    case 115200: s = B115200; return true;
    case 230400: s = B230400; return true;
    case 460800: s = B460800; return true;
    case 500000: s = B500000; return true;
    case 921600: s = B921600; return true;
    case 1000000: s = B1000000; return true;
    case 1500000: s = B1500000; return true;
    case 2000000: s = B2000000; return true;
    case 3000000: s = B3000000; return true;
    default: return false;
  }
}

}  // namespace

bool configure_raw(int fd, std::uint32_t baud) noexcept {
  speed_t speed{};
  if (!baud_to_speed(baud, speed)) return false;
  termios t{};
  if (tcgetattr(fd, &t) != 0) return false;
  cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (cfsetispeed(&t, speed) != 0 || cfsetospeed(&t, speed) != 0) return false;
  return tcsetattr(fd, TCSANOW, &t) == 0;
}

PosixSerialPort::PosixSerialPort(std::string path, std::uint32_t baud, const hal::Clock& clock,
                                 std::uint32_t reopen_interval_ms)
    : path_(std::move(path)),
      baud_(baud),
      clock_(clock),
      reopen_interval_us_(static_cast<std::uint64_t>(reopen_interval_ms) * 1000u) {}

PosixSerialPort::~PosixSerialPort() { close(); }

bool PosixSerialPort::open() noexcept {
  if (fd_ >= 0) return true;
  attempted_ = true;
  last_attempt_us_ = clock_.now_us();
  const int fd = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  if (!configure_raw(fd, baud_)) {
    ::close(fd);
    return false;
  }
  tcflush(fd, TCIFLUSH);
  fd_ = fd;
  if (opens_++ > 0) ++reconnects_;
  return true;
}

void PosixSerialPort::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void PosixSerialPort::lost() noexcept {
  close();
  ++disconnects_;
}

bool PosixSerialPort::ensure_open() noexcept {
  if (fd_ >= 0) return true;
  if (attempted_ && clock_.now_us() - last_attempt_us_ < reopen_interval_us_) return false;
  return open();
}

hal::IoStatus PosixSerialPort::read(std::span<std::uint8_t> buf, std::size_t& n_read, std::uint64_t& t_rx_us,
                                    std::uint32_t timeout_ms) noexcept {
  n_read = 0;
  if (!ensure_open()) {
    // Wait as a read would, so a caller's loop does not spin while the device is gone.
    ::poll(nullptr, 0, static_cast<int>(timeout_ms));
    return hal::IoStatus::Disconnected;
  }
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, static_cast<int>(timeout_ms));
  if (r < 0) return errno == EINTR ? hal::IoStatus::Timeout : hal::IoStatus::Error;
  if (r == 0) return hal::IoStatus::Timeout;
  if (p.revents & POLLIN) {
    const ssize_t n = ::read(fd_, buf.data(), buf.size());
    t_rx_us = clock_.now_us();
    if (n > 0) {
      n_read = static_cast<std::size_t>(n);
      return hal::IoStatus::Ok;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return hal::IoStatus::Timeout;
    lost();  // n == 0 (hang-up) or EIO/ENXIO: the device went away
    return hal::IoStatus::Disconnected;
  }
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    lost();
    return hal::IoStatus::Disconnected;
  }
  return hal::IoStatus::Timeout;
}

hal::IoStatus PosixSerialPort::write(std::span<const std::uint8_t> bytes, std::size_t& n_written,
                                     std::uint32_t timeout_ms) noexcept {
  n_written = 0;
  if (!ensure_open()) return hal::IoStatus::Disconnected;
  pollfd p{fd_, POLLOUT, 0};
  const int r = ::poll(&p, 1, static_cast<int>(timeout_ms));
  if (r <= 0) return r == 0 ? hal::IoStatus::Timeout : hal::IoStatus::Error;
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    lost();
    return hal::IoStatus::Disconnected;
  }
  const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  if (n > 0) {
    n_written = static_cast<std::size_t>(n);
    return hal::IoStatus::Ok;
  }
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return hal::IoStatus::Timeout;
  lost();
  return hal::IoStatus::Disconnected;
}

PtyPair::~PtyPair() { close(); }

bool PtyPair::open() noexcept {
  close();
  char name[256] = {};
  if (::openpty(&master_, &slave_, name, nullptr, nullptr) != 0) return false;
  termios t{};
  for (int fd : {master_, slave_}) {
    if (tcgetattr(fd, &t) == 0) {
      cfmakeraw(&t);
      tcsetattr(fd, TCSANOW, &t);
    }
  }
  const int fl = fcntl(master_, F_GETFL);
  fcntl(master_, F_SETFL, fl | O_NONBLOCK);
  slave_path_ = name;
  return true;
}

void PtyPair::close() noexcept {
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
  slave_ = master_ = -1;
}

bool PtyPair::write_all(const std::uint8_t* data, std::size_t n, int timeout_ms) noexcept {
  std::size_t done = 0;
  while (done < n) {
    pollfd p{master_, POLLOUT, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    const ssize_t w = ::write(master_, data + done, n - done);
    if (w < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace boundloc::platform
