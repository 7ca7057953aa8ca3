// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <span>
#include <thread>

#include "boundloc/codec/nlink.hpp"
#include "boundloc/integrity.hpp"
#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/platform/camera/frame_source.hpp"
#include "boundloc/platform/node/chunk_ring.hpp"
#include "boundloc/platform/node/node.hpp"

namespace boundloc::node {
namespace {

void say(std::FILE* diag, const std::string& s) {
  if (diag == nullptr) return;
  std::fprintf(diag, "boundloc-node: %s\n", s.c_str());
  std::fflush(diag);
}

enum Port : std::uint8_t { kUwb = 0, kAutopilot = 1, kCoop = 2, kPorts = 3 };

/// The decoders' sink: forwards to the node's AssemblerSink, counts per source and drops
/// this robot's own cooperative messages echoed on a shared link.
class Inputs final : public codec::MavlinkSink, public codec::CoopSink {
 public:
  Inputs(pipeline::AssemblerSink& s, std::int32_t self, NodeStats& st) noexcept : s_(s), self_(self), st_(st) {}
  void on_attitude(const hal::AttitudeSample& x) noexcept override { ++st_.autopilot_samples, s_.on_attitude(x); }
  void on_altitude(const hal::AltitudeSample& x) noexcept override { ++st_.autopilot_samples, s_.on_altitude(x); }
  void on_range(const hal::RangeSample& x) noexcept override { ++st_.uwb_samples, s_.on_range(x); }
  void on_coop(const codec::CoopMessage& m, std::uint64_t t) noexcept override {
    if (m.robot_id == static_cast<std::uint8_t>(self_)) return;
    ++st_.coop_messages;
    s_.on_coop(m, t);
  }

 private:
  pipeline::AssemblerSink& s_;
  std::int32_t self_;
  NodeStats& st_;
};

/// Signing timestamps: 10 µs units since 2015-01-01 of the real-time clock, strictly
/// increasing per link (MAVLink message signing).
class SignClock {
 public:
  enum Link : std::uint8_t { kMavLink = 0, kCoopLink = 1 };
  [[nodiscard]] static std::uint64_t wall_now() noexcept {
    const auto us =
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    const std::int64_t since = us / 10 - static_cast<std::int64_t>(codec::kSignEpochUnixS) * 100'000;
    return since > 0 ? static_cast<std::uint64_t>(since) : 0;
  }
  [[nodiscard]] std::uint64_t next(Link l) noexcept {
    const std::uint64_t t = std::max(wall_now(), last_[l] + 1);
    last_[l] = t;
    return t;
  }

 private:
  std::array<std::uint64_t, 2> last_{};
};

}  // namespace

camera::CameraModel fallback_camera() noexcept {
  camera::CameraModel c;
  c.fx = c.fy = 500;
  c.cx = 320;
  c.cy = 240;
  c.width = 640;
  c.height = 480;
  return c;
}

bool load_camera_files(const NodeConfig& cfg, camera::CameraModel& cam, camera::LandmarkMap& map, std::FILE* diag) {
  bool ok = true;
  std::string e;
  if (!platform::camera::load_calibration(cfg.calibration, cam, e)) {
    say(diag, "calibration: " + e + " -- camera disabled, running on the other sensors");
    ok = false;
    cam = fallback_camera();
  }
  if (!platform::camera::load_landmark_map(cfg.landmarks, map, e)) {
    say(diag, "landmarks: " + e + " -- camera disabled, running on the other sensors");
    ok = false;
    map.clear();
  }
  return ok;
}

Node::Node(const NodeConfig& cfg, const camera::CameraModel& cam, const camera::LandmarkMap& map)
    : cfg_(cfg), cam_(std::make_unique<camera::CameraModel>(cam)), map_(std::make_unique<camera::LandmarkMap>(map)) {}

Node::~Node() = default;

bool Node::setup(std::string& error) {
  scene_ = std::make_unique<Problem>();
  acfg_ = std::make_unique<pipeline::AssemblerConfig>();
  if (!build_scene(cfg_, *cam_, *map_, *scene_, *acfg_, error)) return false;
  assembler_ = std::make_unique<pipeline::EpochAssembler>(*acfg_, *scene_);
  sink_ = std::make_unique<pipeline::AssemblerSink>(*assembler_);
  pipe_ = std::make_unique<FramePipeline>(*assembler_, *cam_, *map_);
  return true;
}

bool Node::enable_camera(std::string& error) {
  platform::camera::RoiConfig roi;
  roi.enabled = cfg_.roi_enabled;
  roi.full_frame_every = cfg_.roi_full_frame_every;
  camera_on_ = pipe_ && pipe_->init(cfg_.pixel_bound_px, cfg_.refine_edges, error, roi, cfg_.detector_threads);
  return camera_on_;
}

void Node::epoch(std::uint64_t t_us, const cv::Mat* image, const hal::Clock& clock, std::uint64_t deadline_us,
                 EpochReport& out) {
  pipe_->epoch(t_us, image, clock, deadline_us, out);
}

codec::CoopMessage Node::own_message(std::uint64_t t_us, std::uint16_t seq) noexcept {
  return assembler_->own_message(t_us, seq);
}

NodeStats Node::run(NodePorts ports, const hal::Clock& clock, std::FILE* log, std::FILE* diag,
                    const volatile std::sig_atomic_t& stop, long max_epochs) {
  NodeStats st;
  assembler_->set_clock_start(clock.now_us());  // echoes of a previous run are not transfers
  codec::NlinkDecoder uwb_dec;
  codec::MavlinkConfig mc;
  mc.heading_offset_rad = cfg_.heading_offset_rad;
  mc.has_key = cfg_.mavlink_key_set;
  mc.require_signature = cfg_.mavlink_require_signed;
  mc.key = cfg_.mavlink_key;
  codec::MavlinkDecoder ap_dec(mc);
  codec::CoopAuth ca;
  ca.has_key = cfg_.coop_key_set;
  ca.require_signed = cfg_.coop_require_signed;
  ca.key = cfg_.coop_key;
  codec::CoopDecoder coop_dec(ca);
  SignClock sign_clock;
  Inputs inputs(*sink_, cfg_.robot_id, st);
  std::string e;

  const bool camera_ok = camera_on_ && !cfg_.camera.empty();
  std::unique_ptr<platform::camera::FrameSource> src;
  std::uint64_t next_open_us = 0;
  auto try_open_camera = [&]() {
    if (!camera_ok || src || clock.now_us() < next_open_us) return;
    src = platform::camera::open_frame_source(cfg_.camera, e);
    if (!src) {
      say(diag, "camera " + cfg_.camera + ": " + e + " (retrying every second, running on the other sensors)");
      next_open_us = clock.now_us() + kCameraRetryUs;
    } else {
      say(diag, "camera " + src->describe());
    }
  };
  try_open_camera();
  if (diag != nullptr) {
    std::fprintf(diag, "boundloc-node: running (robot %d, %zu teammates, camera %s, deadline %.1f ms per frame)\n",
                 cfg_.robot_id, cfg_.teammates.size(), camera_ok ? "on" : "off",
                 static_cast<double>(cfg_.deadline_us()) / 1000.0);
    std::fflush(diag);
  }

  // Serial reader thread: reads the ports as bytes arrive, so receive times stay within
  // the read timeout even while this thread detects and solves; this thread decodes the
  // queued chunks (the assembler is used by one thread only, and each port by the reader).
  ChunkRing<kRxChunkBytes> rx(kRxChunks);
  ChunkRing<kTxChunkBytes> tx(kTxChunks);
  std::atomic<bool> reader_stop{false};
  std::atomic<std::uint64_t> first_rx{0};
  std::array<hal::ByteStream*, kPorts> port{&ports.uwb, &ports.autopilot, ports.coop};
  std::thread reader([&] {
    std::array<std::uint8_t, kRxChunkBytes> rb{};
    for (;;) {
      const bool stopping = reader_stop.load();
      const std::size_t sent = tx.drain([&](const auto& c) {
        std::size_t w = 0;
        if (port[c.port] != nullptr) (void)port[c.port]->write(c.view(), w, kWriteTimeoutMs);
      });
      if (stopping && sent == 0) break;  // everything queued before the stop was sent
      for (std::uint8_t k = 0; k < kPorts; ++k) {
        if (port[k] == nullptr) continue;
        std::size_t n = 0;
        std::uint64_t t = 0;
        const hal::IoStatus s = port[k]->read(std::span<std::uint8_t>(rb), n, t, kReadTimeoutMs);
        if (s != hal::IoStatus::Ok || n == 0) continue;
        std::uint64_t expected = 0;
        first_rx.compare_exchange_strong(expected, t);
        (void)rx.push(k, t, std::span<const std::uint8_t>(rb.data(), n));
      }
    }
  });

  std::uint64_t first_rx_us = 0;  // first serial byte (aligned camera time)
  auto drain = [&]() {
    const std::uint64_t now_ts = SignClock::wall_now();
    ap_dec.set_local_timestamp(now_ts);
    coop_dec.set_local_timestamp(now_ts);
    rx.drain([&](const auto& c) {
      if (c.port == kUwb) uwb_dec.feed(c.view(), c.t_us, inputs);
      else if (c.port == kAutopilot) ap_dec.feed(c.view(), c.t_us, inputs);
      else coop_dec.feed(c.view(), c.t_us, inputs);
    });
    if (first_rx_us == 0) first_rx_us = first_rx.load();
    st.coop_unsigned = coop_dec.unsigned_rejected();
    st.coop_forged = coop_dec.forged();
    st.coop_replayed = coop_dec.replayed();
    st.mav_bad_signature = ap_dec.bad_signature();
    st.mav_replayed = ap_dec.replayed();
  };

  std::array<std::uint8_t, kTxChunkBytes> out{};
  std::array<std::uint8_t, codec::kMavMaxPayload> pl{};
  std::uint8_t mav_seq = 0;
  std::uint16_t coop_seq = 0;
  EpochReport rep;
  auto run_epoch = [&](std::uint64_t t_us, const cv::Mat* img, const std::string& img_err) {
    drain();
    pipe_->epoch(t_us, img, clock, cfg_.deadline_us(), rep);
    if (!img_err.empty()) rep.image_error = img_err;
    ++st.epochs;
    const Result& r = *rep.result;
    const bool feasible = r.status != SolveStatus::Infeasible && r.status != SolveStatus::InvalidProblem;
    if (feasible) ++st.guaranteed;
    else ++st.empty;
    // Own robot is index 0; the estimate published is the log's (published_estimate()).
    const bool have_own = feasible && r.robots.size() > 0;
    Pose est{};
    const Integrity in = own_integrity(rep, cfg_.alert_limits, est);
    if (in.flag) ++st.integrity_flags;
    if (log != nullptr) {
      std::fprintf(log, "%s\n", epoch_json(rep, cfg_.robot_id, &cfg_.alert_limits).c_str());
      std::fflush(log);
    }
    auto send_mav = [&](std::uint32_t id, std::size_t len) {
      const codec::MavHeader hd{mav_seq++, 1, 197};
      const std::span<const std::uint8_t> payload = std::span(pl).first(len);
      const std::size_t n =
          cfg_.mavlink_key_set
              ? codec::encode_mav_v2_signed(
                    id, payload, hd, {cfg_.mavlink_key, cfg_.mavlink_link_id, sign_clock.next(SignClock::kMavLink)},
                    out)
              : codec::encode_mav_v2(id, payload, hd, out);
      if (n > 0 && !tx.push(kAutopilot, t_us, std::span<const std::uint8_t>(out.data(), n))) ++st.tx_dropped;
    };
    if (have_own) {  // an empty domain is not sent as a position; ODOMETRY says it failed
      if (cfg_.send_vision_position)
        send_mav(codec::mavmsg::kVisionPositionEstimate,
                 codec::pack(codec::vision_position_from_integrity(est, in, t_us, 0), pl));
    }
    if (cfg_.send_odometry)
      send_mav(codec::mavmsg::kOdometry, codec::pack(codec::odometry_from_integrity(est, in, t_us, 0), pl));
    if (ports.coop != nullptr) {
      codec::CoopMessage m = assembler_->own_message(t_us, coop_seq++);
      m.t_send_us = clock.now_us();  // before the frame is queued, so before it leaves
      const std::size_t n = cfg_.coop_key_set
                                ? codec::encode_coop_signed(
                                      m, {cfg_.coop_key, cfg_.coop_link_id, sign_clock.next(SignClock::kCoopLink)}, out)
                                : codec::encode_coop(m, out);
      if (n > 0 && !tx.push(kCoop, t_us, std::span<const std::uint8_t>(out.data(), n))) ++st.tx_dropped;
    }
  };

  // The next camera frame; end of stream and bad frames are said on diag (`bad`: what
  // happens to the epoch of a bad frame).
  platform::camera::Frame frame;
  bool camera_done = false;
  auto next_frame = [&](const char* bad) {
    const platform::camera::FrameStatus s = src->read(frame, e);
    if (s == platform::camera::FrameStatus::Ok) {
      ++st.frames;
    } else if (s == platform::camera::FrameStatus::EndOfStream) {
      say(diag, "camera: end of stream, going on with the other sensors");
      camera_done = true;
    } else {
      ++st.bad_frames;
      say(diag, "camera: " + e + " " + bad);
    }
    return s;
  };

  const std::uint64_t period_us = static_cast<std::uint64_t>(cfg_.frame_period_ms * 1000.0);
  bool have_pending = false, frame0_set = false, have_last = false;
  std::uint64_t frame0_us = 0, pending_t_us = 0, last_t_us = 0;  // last: the last aligned epoch's stamp
  std::uint64_t next_epoch_us = clock.now_us() + period_us;
  while (stop == 0 && (max_epochs < 0 || st.epochs < max_epochs)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    drain();
    try_open_camera();
    const std::uint64_t now = clock.now_us();
    if (src && !camera_done && cfg_.camera_time_aligned) {
      // Replayed frames: the first frame is put at the first serial byte's time.
      if (first_rx_us == 0) continue;
      if (!have_pending) {
        const platform::camera::FrameStatus s = next_frame("(frame skipped)");
        if (s == platform::camera::FrameStatus::Ok) {
          if (!frame0_set) frame0_us = frame.t_sample_us, frame0_set = true;
          pending_t_us = first_rx_us + (frame.t_sample_us - frame0_us);
          have_pending = true;
        } else if (s == platform::camera::FrameStatus::EndOfStream) {
          next_epoch_us = now + period_us;
        }
      }
      // A gap in the recording (a camera dropout): epochs without image on the frames' ticks.
      if (have_pending && have_last) {
        if (const auto g = gap_epoch_us(last_t_us, pending_t_us, period_us, now, kAlignedTransportUs)) {
          last_t_us = *g;
          run_epoch(*g, nullptr, {});
          continue;
        }
      }
      if (have_pending && now >= pending_t_us + kAlignedTransportUs) {
        have_pending = false;
        last_t_us = pending_t_us, have_last = true;
        run_epoch(pending_t_us, &frame.image, {});
      }
      continue;
    }
    if (now < next_epoch_us) continue;
    next_epoch_us += period_us;
    if (next_epoch_us < now) next_epoch_us = now + period_us;
    if (src && !camera_done) {
      if (next_frame("(epoch without image)") == platform::camera::FrameStatus::Ok)
        run_epoch(frame.t_sample_us, &frame.image, {});
      else run_epoch(now, nullptr, e);
      continue;
    }
    run_epoch(now, nullptr, {});
  }
  reader_stop = true;
  reader.join();
  st.rx_dropped = rx.dropped();
  return st;
}

}  // namespace boundloc::node
