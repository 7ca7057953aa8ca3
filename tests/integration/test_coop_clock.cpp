// SPDX-License-Identifier: Apache-2.0
// Two robots whose clocks differ: robot 2's clock is robot 1's shifted by +-0.5 s and
// running 100 ppm fast or slow. They exchange cooperative messages through a real
// pseudo-terminal (robot 1 on the slave side through PosixSerialPort, robot 2 on the
// master side), each stamping on its own clock. Robot 2 measures its attitude, altitude and
// base range (truth moving near the rate bounds, errors inside the bounds) and broadcasts
// at 2.5 Hz; robot 1 assembles an epoch every 100 ms. Every epoch must hold robot 2's
// truth at the epoch instant, and robot 2's samples must be used (not dropped) in every
// epoch after the first clock transfer, so the test cannot pass by using nothing.
// Before the two-way transfer (coop version 1, the receiver aging teammates' samples on
// its own clock), a teammate 0.5 s ahead looked up to 0.5 s fresher than it was: truth
// outside in 7 of 29 epochs.
// Real time (CLOCK_MONOTONIC) is robot 1's clock and the truth's time axis; nothing is
// asserted on how long anything takes.
#include <gtest/gtest.h>

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "boundloc/codec/coop.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/platform/serial_port.hpp"

namespace boundloc {
namespace {

constexpr double kVz = 0.5, kV = 1.0, kW = 0.5;             // rate bounds: m/s, m/s, rad/s
constexpr double kAttB = 0.01, kAltB = 0.02, kRngB = 0.03;  // error bounds
constexpr std::array<double, 3> kBase{0.0, 0.0, 0.2};

/// Robot 2's clock: robot 1's, shifted by offset_us and running at (1 + drift) its rate.
class TeammateClock final : public hal::Clock {
 public:
  TeammateClock(const hal::Clock& base, std::uint64_t t0_us, double offset_us, double drift)
      : base_(base), t0_(t0_us), off_(offset_us), drift_(drift) {}
  [[nodiscard]] std::uint64_t now_us() const noexcept override { return of(base_.now_us()); }
  /// The reading at robot 1's time t_us.
  [[nodiscard]] std::uint64_t of(std::uint64_t t_us) const noexcept {
    const double e = static_cast<double>(t_us - t0_) * (1.0 + drift_);
    return static_cast<std::uint64_t>(std::floor(static_cast<double>(t0_) + off_ + e));
  }

 private:
  const hal::Clock& base_;
  std::uint64_t t0_;
  double off_, drift_;
};

/// Robot 2's true pose at tau seconds: z and roll move near their rate bounds.
struct Truth {
  double z, roll, pitch, x, y;
};
Truth truth(double tau) {
  return {1.2 + 0.3 * std::sin(1.6 * tau), 0.1 * std::sin(3.0 * tau), 0.1 * std::cos(3.0 * tau),
          1.0 + 0.5 * std::cos(1.2 * tau), 0.5 * std::sin(1.2 * tau)};
}
double base_range(const Truth& t) {
  return std::sqrt((t.x - kBase[0]) * (t.x - kBase[0]) + (t.y - kBase[1]) * (t.y - kBase[1]) +
                   (t.z - kBase[2]) * (t.z - kBase[2]));
}

pipeline::AssemblerConfig team(std::size_t self) {
  pipeline::RobotSensorConfig r;
  r.prior = PoseBox(std::array<Interval, 6>{Interval(-5, 5), Interval(-5, 5), Interval(0, 3), Interval(-0.5, 0.5),
                                            Interval(-0.5, 0.5), Interval(-3.2, 3.2)});
  r.altitude_kind = hal::AltitudeKind::LocalUp;
  r.attitude_bound_rad = kAttB, r.altitude_bound_m = kAltB, r.range_bound_m = kRngB;
  pipeline::AssemblerConfig c;
  (void)c.robots.resize(2);
  c.robots[0] = c.robots[1] = r;
  c.robots[0].robot_id = 1, c.robots[0].uwb_node = 1;
  c.robots[1].robot_id = 2, c.robots[1].uwb_node = 2;
  c.base_node = 0;
  c.self_index = self;
  c.max_age_us = 1'000'000;  // a teammate heard at 2.5 Hz stays usable for a second
  c.max_latency_us = 5'000;
  c.max_speed_mps = kV;
  c.max_vertical_speed_mps = kVz;
  c.max_angular_rate_rps = kW;
  return c;
}

struct Run {
  int epochs = 0, used = 0, misses = 0, first_used = -1;
  std::string first_miss;
};

Run run(double offset_s, double drift, double seconds) {
  Run out;
  platform::PosixClock clock_a;
  const std::uint64_t t0 = clock_a.now_us();
  const TeammateClock clock_b(clock_a, t0, offset_s * 1e6, drift);
  platform::PtyPair pty;
  EXPECT_TRUE(pty.open());
  platform::PosixSerialPort port_a(pty.slave_path(), 115200, clock_a);
  EXPECT_TRUE(port_a.open());
  const int fd_b = pty.master_fd();

  Problem scene;
  pipeline::EpochAssembler a(team(0), scene), b(team(1), scene);
  pipeline::AssemblerSink sink_a(a), sink_b(b);
  codec::CoopDecoder dec_a, dec_b;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::uint8_t buf[codec::kCoopMaxFrame], rb[512];
  std::uint16_t seq_a = 0, seq_b = 0;
  std::uint32_t unmapped = 0;  // samples robot 2 sent before any transfer was possible
  auto tau = [&](std::uint64_t t_us) { return static_cast<double>(t_us - t0) * 1e-6; };

  const std::uint64_t end = t0 + static_cast<std::uint64_t>(seconds * 1e6);
  std::uint64_t next_sense = t0, next_b_send = t0 + 50'000, next_epoch = t0 + 100'000;
  for (std::uint64_t now = clock_a.now_us(); now < end; now = clock_a.now_us()) {
    // Robot 2 senses (truth at the true instant, stamped afterwards on its own clock).
    if (now >= next_sense) {
      next_sense += 20'000;
      const std::uint64_t tc = clock_a.now_us();
      const Truth t = truth(tau(tc));
      const std::uint64_t ts = clock_b.now_us();
      hal::AttitudeSample at;
      at.t_rx_us = at.t_sample_us = ts;
      at.roll_rad = t.roll + kAttB * U(rng);
      at.pitch_rad = t.pitch + kAttB * U(rng);
      b.on_attitude(at);
      hal::AltitudeSample al;
      al.t_rx_us = al.t_sample_us = ts;
      al.kind = hal::AltitudeKind::LocalUp;
      al.altitude_m = t.z + kAltB * U(rng);
      b.on_altitude(al);
      hal::RangeSample rs;
      rs.t_rx_us = rs.t_sample_us = ts;
      rs.from_node = 2;
      rs.to_node = 0;
      rs.range_m = base_range(t) + kRngB * U(rng);
      b.on_range(rs);
    }
    // Robot 2 broadcasts on its clock.
    if (now >= next_b_send) {
      next_b_send += 400'000;
      codec::CoopMessage m = b.own_message(clock_b.now_us(), seq_b++);
      m.t_send_us = clock_b.now_us();
      if (m.echoes.size() == 0)  // robot 2 has not heard robot 1 yet: no transfer, samples unused
        unmapped += (m.has_attitude ? 1 : 0) + (m.has_altitude ? 1 : 0) + (m.has_base_range ? 1 : 0) + m.ranges.size() +
                    m.image_points.size();
      const std::size_t n = codec::encode_coop(m, buf);
      EXPECT_GT(n, 0u);
      EXPECT_EQ(::write(fd_b, buf, n), static_cast<ssize_t>(n));
    }
    // Robot 2 reads robot 1's messages.
    pollfd p{fd_b, POLLIN, 0};
    if (::poll(&p, 1, 0) > 0) {
      const ssize_t n = ::read(fd_b, rb, sizeof rb);
      const std::uint64_t t_rx = clock_b.now_us();
      if (n > 0) dec_b.feed(std::span<const std::uint8_t>(rb, static_cast<std::size_t>(n)), t_rx, sink_b);
    }
    // Robot 1 reads robot 2's messages.
    std::size_t n_read = 0;
    std::uint64_t t_rx = 0;
    if (port_a.read(std::span<std::uint8_t>(rb, sizeof rb), n_read, t_rx, 1) == hal::IoStatus::Ok && n_read > 0)
      dec_a.feed(std::span<const std::uint8_t>(rb, n_read), t_rx, sink_a);
    // Robot 1's epoch: robot 2's truth at the epoch instant must be inside.
    if (now >= next_epoch) {
      next_epoch += 100'000;
      const std::uint64_t te = clock_a.now_us();
      Problem pr;
      const pipeline::AssembleStatus st = a.assemble(te, pr);
      ++out.epochs;
      const Truth t = truth(tau(te));
      const std::optional<std::size_t> k = pr.find_robot(2);
      EXPECT_GE(k, 0);
      if (!k) continue;
      const RobotInput& r2 = pr.robots[*k];
      const PoseBox prior = team(0).robots[1].prior;
      const bool used = r2.prior[pose::kZ].diam() < prior[pose::kZ].diam() && r2.has_range_to_base;
      if (used) {
        ++out.used;
        if (out.first_used < 0) out.first_used = out.epochs;
      }
      const bool inside = st == pipeline::AssembleStatus::Ok && r2.prior[pose::kZ].contains(t.z) &&
                          r2.prior[pose::kRoll].contains(t.roll) && r2.prior[pose::kPitch].contains(t.pitch) &&
                          (!r2.has_range_to_base || r2.range_to_base_m.contains(base_range(t)));
      if (!inside) {
        ++out.misses;
        if (out.first_miss.empty()) {
          char s[256];
          std::snprintf(s, sizeof s, "epoch %d: z %.4f in [%.4f, %.4f], roll %.4f in [%.4f, %.4f]", out.epochs, t.z,
                        r2.prior[pose::kZ].lb(), r2.prior[pose::kZ].ub(), t.roll, r2.prior[pose::kRoll].lb(),
                        r2.prior[pose::kRoll].ub());
          out.first_miss = s;
        }
      }
      codec::CoopMessage m = a.own_message(te, seq_a++);
      m.t_send_us = clock_a.now_us();
      const std::size_t n = codec::encode_coop(m, buf);
      std::size_t w = 0;
      EXPECT_EQ(port_a.write(std::span<const std::uint8_t>(buf, n), w, 50), hal::IoStatus::Ok);
    }
  }
  std::printf(
      "offset %+.1f s, drift %+.0f ppm: %d epochs, robot 2 used in %d (from epoch %d), truth outside in %d; "
      "robot 1: clock transfers %u, samples without a clock offset %u\n",
      offset_s, drift * 1e6, out.epochs, out.used, out.first_used, out.misses, a.counters().clock_transfers,
      a.counters().clock_unknown);
  EXPECT_EQ(dec_a.old_versions() + dec_b.old_versions(), 0u);
  EXPECT_GT(a.counters().clock_transfers, 0u);
  // Robot 2's first message (at 0.05 s) normally comes before it heard robot 1: no offset, not used.
  EXPECT_EQ(a.counters().clock_unknown, unmapped);
  return out;
}

void check(const Run& r) {
  EXPECT_GE(r.epochs, 20);
  EXPECT_EQ(r.misses, 0) << r.first_miss;
  // Robot 2's second message (0.45 s) echoes robot 1's first (0.1 s): used from epoch 5 on.
  ASSERT_GE(r.first_used, 1);
  EXPECT_EQ(r.used, r.epochs - r.first_used + 1) << "robot 2's samples dropped after the clock transfer";
}

TEST(CoopClockIntegration, TeammateAheadByHalfASecondAndFast) { check(run(+0.5, +100e-6, 3.0)); }
TEST(CoopClockIntegration, TeammateBehindByHalfASecondAndSlow) { check(run(-0.5, -100e-6, 3.0)); }

}  // namespace
}  // namespace boundloc
