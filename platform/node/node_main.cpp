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
// The loop itself is boundloc::node::Node (boundloc/platform/node/node.hpp).
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "boundloc/cli/cli.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/platform/node/node.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/platform/serial_port.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

using namespace boundloc;

void err(const std::string& s) {
  std::fprintf(stderr, "boundloc-node: %s\n", s.c_str());
  std::fflush(stderr);
}

}  // namespace

int main(int argc, char** argv) {
  std::string cfg_path;
  long max_epochs = -1;  // -1: until SIGINT/SIGTERM
  CLI::App app{
      "The onboard localisation node: reads CONFIG, then per camera frame logs the pose domain (JSON "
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
  auto cam = std::make_unique<camera::CameraModel>();
  auto map = std::make_unique<camera::LandmarkMap>();
  const bool camera_files = node::load_camera_files(cfg, *cam, *map, stderr);
  auto n = std::make_unique<node::Node>(cfg, *cam, *map);
  if (!n->setup(e)) {
    err("configuration: " + e);
    return 2;
  }
  if (camera_files && !cfg.camera.empty() && !n->enable_camera(e)) err(e + " -- camera disabled");

  std::FILE* log = stdout;
  if (cfg.log != "-" && (log = std::fopen(cfg.log.c_str(), "w")) == nullptr) {
    err("cannot write the log " + cfg.log);
    return 2;
  }

  platform::PosixClock clock(cfg.clock_offset_us);
  platform::PosixSerialPort uwb(cfg.uwb_port.path, cfg.uwb_port.baud, clock);
  platform::PosixSerialPort ap(cfg.autopilot_port.path, cfg.autopilot_port.baud, clock);
  std::unique_ptr<platform::PosixSerialPort> coop;
  if (cfg.coop_port.given())
    coop = std::make_unique<platform::PosixSerialPort>(cfg.coop_port.path, cfg.coop_port.baud, clock);
  if (!uwb.open()) err("uwb port " + cfg.uwb_port.path + ": cannot open (retrying)");
  if (!ap.open()) err("autopilot port " + cfg.autopilot_port.path + ": cannot open (retrying)");
  if (coop && !coop->open()) err("coop port " + cfg.coop_port.path + ": cannot open (retrying)");

  const node::NodeStats s = n->run({uwb, ap, coop.get()}, clock, log, stderr, g_stop, max_epochs);
  uwb.close();
  ap.close();
  if (coop) coop->close();
  if (log != stdout) std::fclose(log);
  if (s.rx_dropped > 0 || s.tx_dropped > 0)
    err("dropped: received chunks " + std::to_string(s.rx_dropped) + " (receive ring full), frames to send " +
        std::to_string(s.tx_dropped) + " (send ring full)");
  std::fprintf(stderr,
               "boundloc-node: stopped: epochs %ld (guaranteed %ld, empty %ld), frames %ld, bad frames %ld, "
               "uwb samples %llu, autopilot samples %llu, coop messages %llu\n",
               s.epochs, s.guaranteed, s.empty, s.frames, s.bad_frames, static_cast<unsigned long long>(s.uwb_samples),
               static_cast<unsigned long long>(s.autopilot_samples), static_cast<unsigned long long>(s.coop_messages));
  std::fprintf(stderr,
               "boundloc-node: links: coop unsigned %llu, forged %llu, replayed %llu; autopilot bad signature %llu, "
               "replayed %llu; integrity flags %ld\n",
               static_cast<unsigned long long>(s.coop_unsigned), static_cast<unsigned long long>(s.coop_forged),
               static_cast<unsigned long long>(s.coop_replayed), static_cast<unsigned long long>(s.mav_bad_signature),
               static_cast<unsigned long long>(s.mav_replayed), s.integrity_flags);
  return 0;
}
