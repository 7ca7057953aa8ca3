// SPDX-License-Identifier: Apache-2.0
// boundloc::node::Node on in-memory byte streams (no pty, no camera): what goes in on the
// UWB, autopilot and coop streams reaches the assembler, each epoch is logged and sent to
// the autopilot and the team; and the fixed chunk ring that carries the bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/nlink.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/platform/node/chunk_ring.hpp"
#include "boundloc/platform/node/node.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "support/alloc_guard.hpp"

using namespace boundloc;

namespace {

/// A scripted device: read() hands out the queued pieces one per call, stamped with the
/// clock at the read; write() keeps what the node sent.
class MemoryStream final : public hal::ByteStream {
 public:
  explicit MemoryStream(const hal::Clock& c) : clock_(c) {}
  void queue(std::span<const std::uint8_t> b) {
    std::lock_guard<std::mutex> g(m_);
    in_.emplace_back(b.begin(), b.end());
  }
  std::vector<std::uint8_t> written() const {
    std::lock_guard<std::mutex> g(m_);
    return out_;
  }
  hal::IoStatus read(std::span<std::uint8_t> buf, std::size_t& n, std::uint64_t& t,
                     std::uint32_t timeout_ms) noexcept override {
    n = 0;
    {
      std::lock_guard<std::mutex> g(m_);
      if (!in_.empty()) {
        std::vector<std::uint8_t>& p = in_.front();
        n = std::min(buf.size(), p.size());
        std::copy(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(n), buf.begin());
        p.erase(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(n));
        if (p.empty()) in_.pop_front();
        t = clock_.now_us();
        return hal::IoStatus::Ok;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
    return hal::IoStatus::Timeout;
  }
  hal::IoStatus write(std::span<const std::uint8_t> b, std::size_t& n, std::uint32_t) noexcept override {
    std::lock_guard<std::mutex> g(m_);
    out_.insert(out_.end(), b.begin(), b.end());
    n = b.size();
    return hal::IoStatus::Ok;
  }
  bool is_connected() const noexcept override { return true; }

 private:
  const hal::Clock& clock_;
  mutable std::mutex m_;
  std::deque<std::vector<std::uint8_t>> in_;
  std::vector<std::uint8_t> out_;
};

const char* kConfig =
    "boundloc-node 1\nrobot_id = 1\nuwb_node = 1\nteammate = 2 2\nbase_node = 0\nbase_position = 0 0 0\n"
    "uwb_port = mem\nautopilot_port = mem\ncoop_port = mem\ncalibration = none\nlandmarks = none\n"
    "altitude = local_up\nprior = -3 3 -3 3 0 2 -0.3 0.3 -0.3 0.3 -3.1416 3.1416\n"
    "frame_period_ms = 20\nmax_age_ms = 10000\nmax_latency_ms = 30\n";

std::vector<std::uint8_t> mav(std::uint32_t id, std::span<std::uint8_t, codec::kMavMaxPayload> pl, std::size_t n) {
  std::vector<std::uint8_t> f(codec::kMavMaxFrame);
  f.resize(codec::encode_mav_v2(id, std::span<const std::uint8_t>(pl.data(), n), {0, 1, 1}, f));
  return f;
}

std::vector<std::uint8_t> coop_frame(std::uint8_t robot, double z) {
  codec::CoopMessage m;
  m.robot_id = robot;
  m.has_altitude = true;
  m.z_m = Interval(z - 0.05, z + 0.05);
  std::vector<std::uint8_t> f(codec::kCoopMaxFrame);
  f.resize(codec::encode_coop(m, f));
  return f;
}

struct MavCount final : codec::MavlinkSink {
  std::size_t vpe = 0;
  void on_frame(const codec::MavFrame& f) noexcept override {
    vpe += f.msgid == codec::mavmsg::kVisionPositionEstimate;
  }
};
struct CoopCount final : codec::CoopSink {
  std::size_t own = 0, other = 0, with_domain = 0;
  PoseBox last_hull;
  void on_coop(const codec::CoopMessage& m, std::uint64_t) noexcept override {
    (m.robot_id == 1 ? own : other)++;
    if (!m.has_domain) return;
    ++with_domain;  // the epoch's own domain, at the epoch's instant (no frame: no slack)
    EXPECT_EQ(m.domain.dt_us, 0);
    EXPECT_EQ(m.domain.span_us, 0u);
    last_hull = m.domain.hull;
  }
};

}  // namespace

TEST(Node, RunsOnInMemoryStreams) {
  // GIVEN a node without a camera whose three ports are in-memory streams holding one UWB
  // range to the base, an attitude and an altitude, a teammate's message and this robot's
  // own message echoed on the shared coop link
  node::NodeConfig cfg;
  std::string err;
  ASSERT_TRUE(node::parse_node_config(kConfig, "", cfg, err)) << err;
  const camera::LandmarkMap map;
  node::Node n(cfg, node::fallback_camera(), map);
  ASSERT_TRUE(n.setup(err)) << err;
  platform::PosixClock clock;
  MemoryStream uwb(clock), ap(clock), coop(clock);
  std::array<std::uint8_t, 64> ub{};
  const codec::NlinkNodeEntry base{1, 0, 1000, 0, 0};
  codec::NlinkNodeFrame3 f3;
  f3.id = 1;
  f3.entries = std::span<const codec::NlinkNodeEntry>(&base, 1);
  uwb.queue(std::span<const std::uint8_t>(ub.data(), codec::encode_nlink_node_frame3(f3, ub)));
  std::array<std::uint8_t, codec::kMavMaxPayload> pl{};
  codec::MavAttitude att;
  ap.queue(mav(codec::mavmsg::kAttitude, pl, codec::pack(att, pl)));
  codec::MavAltitude alt;
  alt.altitude_local = 1.0F;
  ap.queue(mav(codec::mavmsg::kAltitude, pl, codec::pack(alt, pl)));
  coop.queue(coop_frame(2, 1.5));
  coop.queue(coop_frame(1, 1.0));

  // WHEN it runs four epochs
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  const volatile std::sig_atomic_t stop = 0;
  const node::NodeStats st = n.run({uwb, ap, &coop}, clock, log, nullptr, stop, 4);

  // THEN every sample reached the assembler, the echo was dropped
  EXPECT_EQ(st.epochs, 4);
  EXPECT_EQ(st.uwb_samples, 1u);
  EXPECT_EQ(st.autopilot_samples, 4u);  // ATTITUDE; ALTITUDE: local, relative, bottom clearance
  EXPECT_EQ(st.coop_messages, 1u);
  EXPECT_EQ(st.rx_dropped, 0u);
  EXPECT_EQ(st.tx_dropped, 0u);
  EXPECT_EQ(st.guaranteed, 4);
  // and each epoch was logged, sent to the autopilot and broadcast to the team
  std::rewind(log);
  std::vector<std::string> lines;
  char buf[8192];
  while (std::fgets(buf, sizeof buf, log) != nullptr) lines.emplace_back(buf);
  std::fclose(log);
  ASSERT_EQ(lines.size(), 4u);
  for (const std::string& l : lines) EXPECT_EQ(l.rfind("{\"t_us\":", 0), 0u) << l;
  // the last epoch used the altitude: robot 1's z is no longer its prior [0, 2]
  const std::string& last = lines.back();
  const auto r1 = last.find("{\"id\":1,"), r2 = last.find("{\"id\":2,");
  ASSERT_TRUE(r1 != std::string::npos && r2 != std::string::npos && r1 < r2) << last;
  EXPECT_EQ(last.substr(r1, r2 - r1).find("\"z\":[0,2]"), std::string::npos) << last;
  codec::MavlinkDecoder md;
  MavCount mc;
  const std::vector<std::uint8_t> to_ap = ap.written();
  md.feed(to_ap, 0, mc);
  EXPECT_EQ(mc.vpe, 4u);
  codec::CoopDecoder cd;
  CoopCount cc;
  const std::vector<std::uint8_t> to_team = coop.written();
  cd.feed(to_team, 0, cc);
  EXPECT_EQ(cc.own, 4u);
  EXPECT_EQ(cc.other, 0u);
  // and each message carried that epoch's own domain: robot 1's z from its altitude
  EXPECT_EQ(cc.with_domain, 4u);
  EXPECT_TRUE(cc.last_hull[pose::kZ].contains(1.0) && cc.last_hull[pose::kZ].is_subset(Interval(0.5, 1.5)));
  EXPECT_TRUE(uwb.written().empty());
}

TEST(Node, SendsNoDomainWhenSwitchedOff) {
  // GIVEN coop_share_domain = 0
  node::NodeConfig cfg;
  std::string err;
  ASSERT_TRUE(node::parse_node_config(std::string(kConfig) + "coop_share_domain = 0\n", "", cfg, err)) << err;
  node::Node n(cfg, node::fallback_camera(), camera::LandmarkMap{});
  ASSERT_TRUE(n.setup(err)) << err;
  platform::PosixClock clock;
  MemoryStream uwb(clock), ap(clock), coop(clock);
  const volatile std::sig_atomic_t stop = 0;
  // WHEN it runs two epochs THEN its messages carry no domain
  EXPECT_EQ(n.run({uwb, ap, &coop}, clock, nullptr, nullptr, stop, 2).epochs, 2);
  codec::CoopDecoder cd;
  CoopCount cc;
  cd.feed(coop.written(), 0, cc);
  EXPECT_EQ(cc.own, 2u);
  EXPECT_EQ(cc.with_domain, 0u);
}

TEST(Node, StopsAtOnceWhenAskedBeforeTheFirstEpoch) {
  // GIVEN a node whose stop flag is already set
  node::NodeConfig cfg;
  std::string err;
  ASSERT_TRUE(node::parse_node_config(kConfig, "", cfg, err)) << err;
  node::Node n(cfg, node::fallback_camera(), camera::LandmarkMap{});
  ASSERT_TRUE(n.setup(err)) << err;
  platform::PosixClock clock;
  MemoryStream uwb(clock), ap(clock);
  const volatile std::sig_atomic_t stop = 1;
  // WHEN it runs, THEN it returns without an epoch and without sending anything
  const node::NodeStats st = n.run({uwb, ap, nullptr}, clock, nullptr, nullptr, stop);
  EXPECT_EQ(st.epochs, 0);
  EXPECT_TRUE(ap.written().empty());
}

TEST(ChunkRing, KeepsOrderWrapsAndCountsWhatItRefuses) {
  // GIVEN a ring of 3 chunks of at most 4 bytes
  node::ChunkRing<4> r(3);
  const std::uint8_t b[5] = {1, 2, 3, 4, 5};
  std::vector<std::pair<int, std::size_t>> seen;
  seen.reserve(16);
  auto take = [&](const auto& c) { seen.emplace_back(c.port, c.n); };
  const test::AllocGuard guard;
  // WHEN it is filled past its capacity and drained twice, wrapping around
  EXPECT_TRUE(r.push(0, 10, std::span(b, 1)));
  EXPECT_TRUE(r.push(1, 11, std::span(b, 2)));
  EXPECT_TRUE(r.push(2, 12, std::span(b, 3)));
  EXPECT_FALSE(r.push(0, 13, std::span(b, 1)));  // full
  EXPECT_FALSE(r.push(0, 14, std::span(b, 5)));  // longer than a chunk
  EXPECT_EQ(r.drain(take), 3u);
  EXPECT_TRUE(r.empty());
  EXPECT_TRUE(r.push(1, 15, std::span(b, 4)));
  EXPECT_TRUE(r.push(2, 16, std::span(b, 0)));
  std::uint64_t t_last = 0;
  std::uint8_t last_byte = 0;
  EXPECT_EQ(r.drain([&](const auto& c) {
    take(c);
    t_last = c.t_us;
    if (c.n > 0) last_byte = c.view().back();
  }),
            2u);
  const std::uint64_t news = guard.count();
  // THEN chunks come out oldest first with their bytes, refusals are counted, and
  // neither push nor drain allocated
  const std::vector<std::pair<int, std::size_t>> want{{0, 1}, {1, 2}, {2, 3}, {1, 4}, {2, 0}};
  EXPECT_EQ(seen, want);
  EXPECT_EQ(t_last, 16u);
  EXPECT_EQ(last_byte, 4);
  EXPECT_EQ(r.dropped(), 2u);
  EXPECT_EQ(news, 0u);
}

namespace gap_epoch_test {
namespace {

constexpr std::uint64_t kP = 200'000, kT = node::Node::kAlignedTransportUs;

/// The aligned loop's stamps (node_runner.cpp) over recorded frame times, with the node's
/// clock lag_us behind each due time: gap epochs (negated) and frame epochs, in order.
std::vector<std::int64_t> stamps(const std::vector<std::uint64_t>& frames, std::uint64_t lag_us) {
  std::vector<std::int64_t> out;
  std::uint64_t last = 0;
  bool have_last = false;
  for (const std::uint64_t f : frames) {
    for (int guard = 0; have_last && guard < 1000; ++guard) {
      const std::uint64_t now = std::max(last + kP + kT, f + kT) + lag_us;  // late, never early
      const auto g = node::gap_epoch_us(last, f, kP, now, kT);
      if (!g) break;
      out.push_back(-static_cast<std::int64_t>(*g));
      last = *g;
    }
    out.push_back(static_cast<std::int64_t>(f));
    last = f, have_last = true;
  }
  return out;
}

TEST(GapEpoch, FillsADropoutOnTheFrameTicksOnly) {
  // GIVEN frames every period at 0..1.0 s, then none until 3.2 s (a 2 s camera dropout)
  std::vector<std::uint64_t> f;
  for (std::uint64_t k = 0; k <= 5; ++k) f.push_back(k * kP);
  for (std::uint64_t k = 16; k <= 18; ++k) f.push_back(k * kP);
  // WHEN the loop runs on time, and 10 s late
  const auto on_time = stamps(f, 0), late = stamps(f, 10'000'000);
  // THEN epochs without image at 1.2 .. 3.0 s, each on a frame tick, and the same when late
  std::vector<std::int64_t> want;
  for (std::int64_t k = 0; k <= 18; ++k) want.push_back(k >= 6 && k <= 15 ? -k * 200'000 : k * 200'000);
  EXPECT_EQ(on_time, want);
  EXPECT_EQ(late, want);
}

TEST(GapEpoch, NoEpochWithoutAGapEvenWhenLateOrJittered) {
  // GIVEN frames every period, one of them 0.4 period late (under 1.5 periods after its predecessor)
  std::vector<std::uint64_t> f;
  for (std::uint64_t k = 0; k < 10; ++k) f.push_back(k * kP + (k == 4 ? 80'000 : 0));
  // WHEN the loop runs on time and far behind its clock
  // THEN only the frames' epochs
  std::vector<std::int64_t> want(f.begin(), f.end());
  EXPECT_EQ(stamps(f, 0), want);
  EXPECT_EQ(stamps(f, 60'000'000), want);
  // and at exactly 1.5 periods neither
  EXPECT_FALSE(node::gap_epoch_us(0, 3 * kP / 2, kP, ~0ull / 2, kT));
  EXPECT_FALSE(node::gap_epoch_us(kP, kP, kP, ~0ull / 2, kT));      // the frame itself
  EXPECT_FALSE(node::gap_epoch_us(2 * kP, kP, kP, ~0ull / 2, kT));  // a frame out of order
  EXPECT_FALSE(node::gap_epoch_us(0, 10 * kP, 0, ~0ull / 2, kT));   // no period
}

TEST(GapEpoch, DueOnlyWhenTheClockPassesTheStampPlusTransport) {
  // GIVEN the last epoch at 1.0 s and the next frame at 2.0 s
  const std::uint64_t last = 1'000'000, next = 2'000'000;
  // WHEN asked before, at and after 1.2 s + the transport allowance
  // THEN none before, 1.2 s from then on
  EXPECT_FALSE(node::gap_epoch_us(last, next, kP, last + kP + kT - 1, kT));
  EXPECT_EQ(node::gap_epoch_us(last, next, kP, last + kP + kT, kT), last + kP);
  EXPECT_EQ(node::gap_epoch_us(last, next, kP, next + 5'000'000, kT), last + kP);
  // and a missing frame (bad or skipped) gives one epoch at its tick
  EXPECT_EQ(node::gap_epoch_us(last, last + 2 * kP, kP, ~0ull / 2, kT), last + kP);
  EXPECT_FALSE(node::gap_epoch_us(last + kP, last + 2 * kP, kP, ~0ull / 2, kT));
}

}  // namespace
}  // namespace gap_epoch_test
