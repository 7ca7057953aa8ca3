// SPDX-License-Identifier: Apache-2.0
// boundloc-node: the onboard localisation node of the companion computer.
//   boundloc-node CONFIG [--max-epochs N]   (--help: the options)
// Reads the configuration (format: include/boundloc/node/node.hpp), opens the serial
// ports (LinkTrack UWB, MAVLink autopilot, cooperative link) and the camera, and per
// camera frame: detects the tags, assembles the epoch, solves with a deadline derived
// from the frame period, logs the domain (JSON line), sends VISION_POSITION_ESTIMATE to
// the autopilot and this robot's cooperative message to the teammates. Exit 0 after
// SIGINT/SIGTERM; 2 on a configuration error. Bad camera inputs (missing or corrupt
// frames, unknown tags, unparsable calibration or map, unplugged camera) are reported
// on stderr and the node goes on with the other sensors.
#include <atomic>
#include <chrono>
#include <csignal>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "boundloc/cli/cli.hpp"
#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/nlink.hpp"
#include "boundloc/node/frame_pipeline.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/platform/camera/frame_source.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/platform/serial_port.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

using namespace boundloc;

/// Forwards autopilot samples to the assembler.
struct AutopilotSink final : codec::MavlinkSink {
  pipeline::EpochAssembler* a = nullptr;
  std::uint64_t samples = 0;
  void on_attitude(const hal::AttitudeSample& s) noexcept override { ++samples, a->on_attitude(s); }
  void on_altitude(const hal::AltitudeSample& s) noexcept override { ++samples, a->on_altitude(s); }
};
struct UwbSink final : hal::SampleSink {
  pipeline::EpochAssembler* a = nullptr;
  std::uint64_t samples = 0;
  void on_range(const hal::RangeSample& s) noexcept override { ++samples, a->on_range(s); }
};
struct CoopSinkFwd final : codec::CoopSink {
  pipeline::EpochAssembler* a = nullptr;
  std::uint8_t self = 0;
  std::uint64_t messages = 0;
  void on_coop(const codec::CoopMessage& m, std::uint64_t t) noexcept override {
    if (m.robot_id == self) return;  // our own broadcast echoed on a shared link
    ++messages;
    a->on_coop(m, t);
  }
};

void err(const std::string& s) {
  std::fprintf(stderr, "boundloc-node: %s\n", s.c_str());
  std::fflush(stderr);
}

}  // namespace

int main(int argc, char** argv) {
  std::string cfg_path;
  long max_epochs = -1;  // -1: until SIGINT/SIGTERM
  CLI::App app{"The onboard localisation node: reads CONFIG, then per camera frame logs the pose domain (JSON "
               "line), sends it to the autopilot and this robot's message to the teammates.",
               "boundloc-node"};
  app.add_option("CONFIG", cfg_path, "node configuration (format: include/boundloc/node/node.hpp)")
      ->type_name("FILE")
      ->required();
  app.add_option("--max-epochs", max_epochs, "stop after N epochs; without it the node runs until SIGINT/SIGTERM")
      ->type_name("N")
      ->transform(cli::integer(1L));
  app.footer("Exit status: 0 after SIGINT/SIGTERM or --max-epochs; 2 bad arguments or configuration.");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  node::NodeConfig cfg;
  std::string e;
  if (!node::load_node_config(cfg_path, cfg, e)) {
    err(e);
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  // Camera model and map: on failure the node runs without the camera.
  bool camera_ok = !cfg.camera.empty();
  auto cam = std::make_unique<camera::CameraModel>();
  auto map = std::make_unique<camera::LandmarkMap>();
  if (!platform::camera::load_calibration(cfg.calibration, *cam, e)) {
    err("calibration: " + e + " -- camera disabled, running on the other sensors");
    camera_ok = false;
    *cam = camera::CameraModel{};
    cam->fx = cam->fy = 500;
    cam->cx = 320;
    cam->cy = 240;
    cam->width = 640;
    cam->height = 480;
  }
  if (!platform::camera::load_landmark_map(cfg.landmarks, *map, e)) {
    err("landmarks: " + e + " -- camera disabled, running on the other sensors");
    camera_ok = false;
    map->clear();
  }
  auto scene = std::make_unique<Problem>();
  auto acfg = std::make_unique<pipeline::AssemblerConfig>();
  if (!node::build_scene(cfg, *cam, *map, *scene, *acfg, e)) {
    err("configuration: " + e);
    return 2;
  }
  auto assembler = std::make_unique<pipeline::EpochAssembler>(*acfg, *scene);
  node::FramePipeline pipe(*assembler, *cam, *map);
  if (camera_ok && !pipe.init(cfg.pixel_bound_px, cfg.refine_edges, e)) {
    err(e + " -- camera disabled");
    camera_ok = false;
  }

  std::FILE* log = stdout;
  if (cfg.log != "-" && (log = std::fopen(cfg.log.c_str(), "w")) == nullptr) {
    err("cannot write the log " + cfg.log);
    return 2;
  }

  platform::PosixClock clock;
  platform::PosixSerialPort uwb(cfg.uwb_port.path, cfg.uwb_port.baud, clock);
  platform::PosixSerialPort ap(cfg.autopilot_port.path, cfg.autopilot_port.baud, clock);
  std::unique_ptr<platform::PosixSerialPort> coop;
  if (cfg.coop_port.given()) coop = std::make_unique<platform::PosixSerialPort>(cfg.coop_port.path, cfg.coop_port.baud, clock);
  if (!uwb.open()) err("uwb port " + cfg.uwb_port.path + ": cannot open (retrying)");
  if (!ap.open()) err("autopilot port " + cfg.autopilot_port.path + ": cannot open (retrying)");
  if (coop && !coop->open()) err("coop port " + cfg.coop_port.path + ": cannot open (retrying)");

  codec::NlinkDecoder uwb_dec;
  codec::MavlinkConfig mc;
  mc.heading_offset_rad = cfg.heading_offset_rad;
  codec::MavlinkDecoder ap_dec(mc);
  codec::CoopDecoder coop_dec;
  UwbSink uwb_sink;
  uwb_sink.a = assembler.get();
  AutopilotSink ap_sink;
  ap_sink.a = assembler.get();
  assembler->set_clock_start(clock.now_us());  // echoes of a previous run are not transfers
  CoopSinkFwd coop_sink;
  coop_sink.a = assembler.get();
  coop_sink.self = static_cast<std::uint8_t>(cfg.robot_id);

  std::unique_ptr<platform::camera::FrameSource> src;
  std::uint64_t next_open_us = 0;
  auto try_open_camera = [&]() {
    if (!camera_ok || src || clock.now_us() < next_open_us) return;
    src = platform::camera::open_frame_source(cfg.camera, e);
    if (!src) {
      err("camera " + cfg.camera + ": " + e + " (retrying every second, running on the other sensors)");
      next_open_us = clock.now_us() + 1'000'000;
    } else {
      std::fprintf(stderr, "boundloc-node: camera %s\n", src->describe().c_str());
    }
  };
  try_open_camera();
  std::fprintf(stderr, "boundloc-node: running (robot %d, %zu teammates, camera %s, deadline %.1f ms per frame)\n",
               cfg.robot_id, cfg.teammates.size(), camera_ok ? "on" : "off",
               static_cast<double>(cfg.deadline_us()) / 1000.0);
  std::fflush(stderr);

  const std::uint64_t period_us = static_cast<std::uint64_t>(cfg.frame_period_ms * 1000.0);
  std::uint64_t first_rx_us = 0;       // first serial byte (aligned camera time)
  bool camera_done = false;
  bool have_pending = false;
  platform::camera::Frame frame;
  std::uint64_t frame0_us = 0, pending_t_us = 0;
  bool frame0_set = false;
  std::uint64_t next_epoch_us = clock.now_us() + period_us;
  std::uint8_t out[codec::kCoopMaxFrame > 300 ? codec::kCoopMaxFrame : 300];
  std::array<std::uint8_t, codec::kMavMaxPayload> pl{};
  std::uint8_t mav_seq = 0;
  std::uint16_t coop_seq = 0;
  long epochs = 0, guaranteed = 0, empty = 0, frames = 0, bad_frames = 0;
  node::EpochReport rep;

  // Serial reader thread: reads the ports as bytes arrive, so receive times stay within
  // the poll timeout even while the main thread detects and solves; the main thread
  // decodes the queued chunks (the assembler is used by one thread only).
  struct Chunk {
    int port;
    std::uint64_t t_rx;
    std::vector<std::uint8_t> bytes;
  };
  std::mutex qm;
  std::deque<Chunk> queue;
  std::atomic<bool> reader_stop{false};
  std::atomic<std::uint64_t> first_rx{0};
  std::deque<Chunk> outq;  // frames to send (port 1 autopilot, 2 coop), under qm
  // The ports are used by this thread only (PosixSerialPort is not thread-safe).
  std::thread reader([&] {
    std::uint8_t rb[1024];
    platform::PosixSerialPort* ports[3] = {&uwb, &ap, coop.get()};
    for (;;) {
      const bool stopping = reader_stop.load();
      std::deque<Chunk> send;
      {
        std::lock_guard<std::mutex> g(qm);
        send.swap(outq);
      }
      if (stopping && send.empty()) break;  // everything queued before the stop was sent
      for (const Chunk& c : send) {
        std::size_t w = 0;
        if (ports[c.port] != nullptr)
          (void)ports[c.port]->write(std::span<const std::uint8_t>(c.bytes.data(), c.bytes.size()), w, 5);
      }
      for (int k = 0; k < 3; ++k) {
        if (ports[k] == nullptr) continue;
        std::size_t n = 0;
        std::uint64_t t = 0;
        const hal::IoStatus st = ports[k]->read(std::span<std::uint8_t>(rb, sizeof rb), n, t, 1);
        if (st != hal::IoStatus::Ok || n == 0) continue;
        std::uint64_t expected = 0;
        first_rx.compare_exchange_strong(expected, t);
        std::lock_guard<std::mutex> g(qm);
        if (queue.size() < 100000) queue.push_back({k, t, std::vector<std::uint8_t>(rb, rb + n)});
      }
    }
  });
  auto drain = [&]() {
    std::deque<Chunk> q;
    {
      std::lock_guard<std::mutex> g(qm);
      q.swap(queue);
    }
    for (const Chunk& c : q) {
      const std::span<const std::uint8_t> b(c.bytes.data(), c.bytes.size());
      if (c.port == 0) uwb_dec.feed(b, c.t_rx, uwb_sink);
      else if (c.port == 1) ap_dec.feed(b, c.t_rx, ap_sink);
      else coop_dec.feed(b, c.t_rx, coop_sink);
    }
    if (first_rx_us == 0) first_rx_us = first_rx.load();
  };
  auto run_epoch = [&](std::uint64_t t_us, const cv::Mat* img, const std::string& img_err) {
    drain();
    pipe.epoch(t_us, img, clock, cfg.deadline_us(), rep);
    if (!img_err.empty()) rep.image_error = img_err;
    ++epochs;
    const Result& r = *rep.result;
    const bool feasible = r.status != SolveStatus::Infeasible && r.status != SolveStatus::InvalidProblem;
    if (feasible) ++guaranteed; else ++empty;
    const std::string line = node::epoch_json(rep, cfg.robot_id);
    std::fprintf(log, "%s\n", line.c_str());
    std::fflush(log);
    if (feasible && r.n_robots > 0) {  // own robot is index 0
      const auto& h = r.robots[0].hull;
      const std::array<Interval, 6> hull{h[0], h[1], h[2], h[3], h[4], h[5]};
      const codec::MavVisionPositionEstimate vpe =
          codec::vision_position_from_domain(std::span<const Interval, 6>(hull), t_us, 0);
      const std::size_t n = codec::encode_mav_v2(codec::mavmsg::kVisionPositionEstimate,
                                                 std::span(pl).first(codec::pack(vpe, pl)), {mav_seq++, 1, 197}, out);
      std::lock_guard<std::mutex> g(qm);
      outq.push_back({1, t_us, std::vector<std::uint8_t>(out, out + n)});
    }
    if (coop) {
      codec::CoopMessage m = assembler->own_message(t_us, coop_seq++);
      m.t_send_us = clock.now_us();  // before the frame is queued, so before it leaves
      const std::size_t n = codec::encode_coop(m, out);
      std::lock_guard<std::mutex> g(qm);
      if (n > 0) outq.push_back({2, t_us, std::vector<std::uint8_t>(out, out + n)});
    }
  };

  while (g_stop == 0 && (max_epochs < 0 || epochs < max_epochs)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    drain();
    try_open_camera();
    const std::uint64_t now = clock.now_us();
    if (src && !camera_done && cfg.camera_time_aligned) {
      // Replayed frames: the first frame is put at the first serial byte's time.
      if (first_rx_us == 0) continue;
      if (!have_pending) {
        const platform::camera::FrameStatus st = src->read(frame, e);
        if (st == platform::camera::FrameStatus::Ok) {
          ++frames;
          if (!frame0_set) frame0_us = frame.t_sample_us, frame0_set = true;
          pending_t_us = first_rx_us + (frame.t_sample_us - frame0_us);
          have_pending = true;
        } else if (st == platform::camera::FrameStatus::EndOfStream) {
          std::fprintf(stderr, "boundloc-node: camera: end of stream, going on with the other sensors\n");
          camera_done = true;
          next_epoch_us = now + period_us;
        } else {
          ++bad_frames;
          err("camera: " + e + " (frame skipped)");
        }
      }
      // Process once the serial bytes up to the frame time (+2 ms transport) are in.
      if (have_pending && now >= pending_t_us + 2000) {
        have_pending = false;
        run_epoch(pending_t_us, &frame.image, {});
      }
      continue;
    }
    if (now < next_epoch_us) continue;
    next_epoch_us += period_us;
    if (next_epoch_us < now) next_epoch_us = now + period_us;
    if (src && !camera_done) {
      const platform::camera::FrameStatus st = src->read(frame, e);
      if (st == platform::camera::FrameStatus::Ok) {
        ++frames;
        run_epoch(frame.t_sample_us, &frame.image, {});
        continue;
      }
      if (st == platform::camera::FrameStatus::EndOfStream) {
        std::fprintf(stderr, "boundloc-node: camera: end of stream, going on with the other sensors\n");
        camera_done = true;
      } else {
        ++bad_frames;
        err("camera: " + e + " (epoch without image)");
      }
      run_epoch(now, nullptr, e);
      continue;
    }
    run_epoch(now, nullptr, {});
  }
  reader_stop = true;
  reader.join();
  uwb.close();
  ap.close();
  if (coop) coop->close();
  if (log != stdout) std::fclose(log);
  std::fprintf(stderr,
               "boundloc-node: stopped: epochs %ld (guaranteed %ld, empty %ld), frames %ld, bad frames %ld, "
               "uwb samples %llu, autopilot samples %llu, coop messages %llu\n",
               epochs, guaranteed, empty, frames, bad_frames, static_cast<unsigned long long>(uwb_sink.samples),
               static_cast<unsigned long long>(ap_sink.samples), static_cast<unsigned long long>(coop_sink.messages));
  return 0;
}
