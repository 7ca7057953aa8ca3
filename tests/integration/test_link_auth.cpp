// SPDX-License-Identifier: Apache-2.0
// Nobody outside the team moves a domain: a node with a team key (coop link) and a MAVLink
// signing key (autopilot link) runs on real pseudo-terminals (its ports are the slave
// sides, opened by PosixSerialPort); the test writes into the master sides what an
// attacker with a radio could send: unsigned frames, frames signed with a wrong key, and
// genuine frames captured earlier and replayed. Every one is rejected and counted, none
// reaches the assembler, and robot 1's z domain stays where the genuine altitude put it
// (a forged 1.8 m altitude would move it off the genuine 1.0 m). Before the signing
// timestamp rule a replayed genuine frame was accepted again.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/platform/node/node.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/platform/serial_port.hpp"

using namespace boundloc;

namespace {

constexpr const char* kKeyHex = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";
constexpr const char* kMavKeyHex = "44560669d254b3dbf9867770023b4ce5e154f36d6a55b411576d7a319cfe98ff";

std::array<std::uint8_t, 32> key_of(const char* hex) {
  std::array<std::uint8_t, 32> k{};
  for (std::size_t i = 0; i < 32; ++i)
    k[i] = static_cast<std::uint8_t>(std::stoul(std::string(hex + 2 * i, 2), nullptr, 16));
  return k;
}

// 10 µs since 2015-01-01 of the real-time clock, as the node stamps and checks.
std::uint64_t sign_now() {
  const auto us =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  return static_cast<std::uint64_t>(us / 10) - 1'420'070'400ull * 100'000ull;
}

std::vector<std::uint8_t> altitude(float z, const std::array<std::uint8_t, 32>* key, std::uint64_t ts,
                                   std::uint8_t seq) {
  std::array<std::uint8_t, codec::kMavMaxPayload> pl{};
  codec::MavAltitude a;
  a.altitude_local = z;
  a.altitude_relative = z;
  a.bottom_clearance = -1.0F;
  const std::size_t n = codec::pack(a, pl);
  std::vector<std::uint8_t> f(codec::kMavMaxFrame);
  const codec::MavHeader h{seq, 1, 1};
  f.resize(key != nullptr ? codec::encode_mav_v2_signed(codec::mavmsg::kAltitude, std::span(pl).first(n), h,
                                                        codec::MavSigning{*key, 0, ts}, f)
                          : codec::encode_mav_v2(codec::mavmsg::kAltitude, std::span(pl).first(n), h, f));
  return f;
}

std::vector<std::uint8_t> coop(std::uint8_t robot, double z, const std::array<std::uint8_t, 32>* key,
                               std::uint64_t ts) {
  codec::CoopMessage m;
  m.robot_id = robot;
  m.has_altitude = true;
  m.z_m = Interval(z - 0.01, z + 0.01);
  std::vector<std::uint8_t> f(codec::kCoopMaxSignedFrame);
  f.resize(key != nullptr ? codec::encode_coop_signed(m, codec::CoopSigning{*key, 2, ts}, f)
                          : codec::encode_coop(m, f));
  return f;
}

// Robot 1's z hull in the epoch's JSON line.
bool own_z(const std::string& line, double& lo, double& hi) {
  const auto r1 = line.find("{\"id\":1,");
  if (r1 == std::string::npos) return false;
  const auto z = line.find("\"z\":[", r1);
  if (z == std::string::npos) return false;
  return std::sscanf(line.c_str() + z, "\"z\":[%lf,%lf]", &lo, &hi) == 2;
}

}  // namespace

TEST(LinkAuthIntegration, UnsignedForgedAndReplayedFramesAreRejectedCountedAndMoveNothing) {
  // GIVEN a node (robot 1, teammate 2) with both keys, its three ports on pseudo-terminals
  platform::PtyPair uwb_pty, ap_pty, coop_pty;
  ASSERT_TRUE(uwb_pty.open() && ap_pty.open() && coop_pty.open());
  const std::string cfg_text =
      std::string(
          "boundloc-node 1\nrobot_id = 1\nuwb_node = 1\nteammate = 2 2\nbase_node = 0\nbase_position = 0 0 0\n"
          "uwb_port = ") +
      uwb_pty.slave_path() + "\nautopilot_port = " + ap_pty.slave_path() + "\ncoop_port = " + coop_pty.slave_path() +
      "\ncalibration = none\nlandmarks = none\naltitude = local_up\n"
      "prior = -3 3 -3 3 0 2 -0.3 0.3 -0.3 0.3 -3.1416 3.1416\nframe_period_ms = 20\nmax_age_ms = 10000\n"
      "max_latency_ms = 30\nmax_vertical_speed_mps = 0.1\ncoop_key = " +
      kKeyHex + "\nmavlink_key = " + kMavKeyHex + "\nvertical_alert_limit_m = 0.5\n";
  node::NodeConfig cfg;
  std::string err;
  ASSERT_TRUE(node::parse_node_config(cfg_text, "", cfg, err)) << err;
  node::Node n(cfg, node::fallback_camera(), camera::LandmarkMap{});
  ASSERT_TRUE(n.setup(err)) << err;
  platform::PosixClock clock;
  platform::PosixSerialPort uwb(uwb_pty.slave_path(), 921600, clock), ap(ap_pty.slave_path(), 921600, clock),
      cl(coop_pty.slave_path(), 115200, clock);
  ASSERT_TRUE(uwb.open() && ap.open() && cl.open());
  const auto team = key_of(kKeyHex), mav = key_of(kMavKeyHex);
  auto wrong = team;
  wrong[0] ^= 0xFF;
  auto wrong_mav = mav;
  wrong_mav[31] ^= 0x01;

  // The autopilot's genuine frames: an altitude of 1.8 m captured by the attacker (T0), then
  // 1.0 m (T0 + 1): the domain holds 1.0 m. The teammate's genuine message, likewise.
  const std::uint64_t t0 = sign_now();
  const auto captured_alt = altitude(1.8F, &mav, t0, 0);
  const auto captured_coop = coop(2, 1.8, &team, t0);
  std::vector<std::uint8_t> genuine = captured_alt;
  const auto g2 = altitude(1.0F, &mav, t0 + 1, 1);
  genuine.insert(genuine.end(), g2.begin(), g2.end());
  ASSERT_TRUE(ap_pty.write_all(genuine.data(), genuine.size()));
  ASSERT_TRUE(coop_pty.write_all(captured_coop.data(), captured_coop.size()));

  // WHEN, while it runs, the attacker sends unsigned, forged and replayed frames on both links
  std::thread attacker([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    const std::uint64_t t = sign_now();
    std::vector<std::uint8_t> a = altitude(1.8F, nullptr, 0, 2);  // unsigned
    const auto forged = altitude(1.8F, &wrong_mav, t, 3);         // wrong key, fresh timestamp
    a.insert(a.end(), forged.begin(), forged.end());
    a.insert(a.end(), captured_alt.begin(), captured_alt.end());  // replayed
    std::array<std::uint8_t, codec::kMavMaxPayload> pl{};
    codec::MavAltitude v1alt;
    v1alt.altitude_local = 1.8F;
    std::vector<std::uint8_t> v1(codec::kMavMaxFrame);
    v1.resize(
        codec::encode_mav_v1(codec::mavmsg::kAltitude, std::span(pl).first(codec::pack(v1alt, pl)), {4, 1, 1}, v1));
    a.insert(a.end(), v1.begin(), v1.end());  // MAVLink 1: cannot be signed
    (void)ap_pty.write_all(a.data(), a.size());
    std::vector<std::uint8_t> c = coop(2, 1.2, nullptr, 0);
    const auto cf = coop(2, 1.2, &wrong, t);
    c.insert(c.end(), cf.begin(), cf.end());
    c.insert(c.end(), captured_coop.begin(), captured_coop.end());
    (void)coop_pty.write_all(c.data(), c.size());
  });
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  const volatile std::sig_atomic_t stop = 0;
  // 25 epochs of 20 ms (the node's own frames must fit the ptys' buffers, read only after
  // the run); the attacker's frames, sent after 30 ms, arrive with about 0.45 s to spare (sent
  // after 150 ms, a CI trial on a loaded machine once missed the last ones).
  constexpr int kEpochs = 25;
  const node::NodeStats st = n.run({uwb, ap, &cl}, clock, log, nullptr, stop, kEpochs);
  attacker.join();

  // THEN each kind is rejected and counted, on each link
  EXPECT_EQ(st.mav_bad_signature, 3u);  // the unsigned v2 and v1 ones (a signature is required) and the forged one
  EXPECT_EQ(st.mav_replayed, 1u);
  EXPECT_EQ(st.coop_unsigned, 1u);
  EXPECT_EQ(st.coop_forged, 1u);
  EXPECT_EQ(st.coop_replayed, 1u);
  // and nothing of theirs reached the assembler: two genuine altitudes (local + relative each), one teammate message
  EXPECT_EQ(st.autopilot_samples, 4u);
  EXPECT_EQ(st.coop_messages, 1u);
  EXPECT_EQ(st.epochs, kEpochs);
  // and robot 1's z stayed at the genuine 1.0 m in every epoch after it arrived
  std::rewind(log);
  char buf[16384];
  int checked = 0;
  bool integrity_logged = false;
  while (std::fgets(buf, sizeof buf, log) != nullptr) {
    const std::string line(buf);
    integrity_logged |= line.find("\"integrity\":{\"hpl_m\":") != std::string::npos;
    double lo = 0, hi = 0;
    ASSERT_TRUE(own_z(line, lo, hi)) << line;
    if (hi - lo > 1.0) continue;  // before the first altitude: the prior
    EXPECT_LE(lo, 1.0) << line;
    EXPECT_GE(hi, 1.0) << line;
    EXPECT_LT(hi, 1.4) << "the domain moved towards a forged or replayed 1.8 m: " << line;
    ++checked;
  }
  std::fclose(log);
  EXPECT_GE(checked, 20);
  EXPECT_TRUE(integrity_logged);
  // The node's own frames are signed: its ODOMETRY and coop messages verify with the keys.
  codec::MavlinkConfig mc;
  mc.has_key = true;
  mc.key = mav;
  mc.require_signature = true;
  codec::MavlinkDecoder md(mc);
  struct Count final : codec::MavlinkSink, codec::CoopSink {
    int odo = 0, vpe = 0, coops = 0;
    void on_frame(const codec::MavFrame& f) noexcept override {
      odo += f.msgid == codec::mavmsg::kOdometry;
      vpe += f.msgid == codec::mavmsg::kVisionPositionEstimate;
    }
    void on_coop(const codec::CoopMessage&, std::uint64_t) noexcept override { ++coops; }
  } cnt;
  std::uint8_t rb[4096];
  for (int i = 0; i < 50; ++i) {
    const ssize_t k = ::read(ap_pty.master_fd(), rb, sizeof rb);
    if (k <= 0) break;
    md.feed(std::span<const std::uint8_t>(rb, static_cast<std::size_t>(k)), 0, cnt);
  }
  EXPECT_EQ(cnt.odo, kEpochs);
  EXPECT_EQ(cnt.vpe, kEpochs);
  EXPECT_EQ(md.bad_signature() + md.replayed(), 0u);
  codec::CoopAuth ca;
  ca.has_key = true;
  ca.key = team;
  codec::CoopDecoder cd(ca);
  for (int i = 0; i < 50; ++i) {
    const ssize_t k = ::read(coop_pty.master_fd(), rb, sizeof rb);
    if (k <= 0) break;
    cd.feed(std::span<const std::uint8_t>(rb, static_cast<std::size_t>(k)), 0, cnt);
  }
  EXPECT_EQ(cnt.coops, kEpochs);
  EXPECT_EQ(cd.signed_frames(), static_cast<std::size_t>(kEpochs));
}
