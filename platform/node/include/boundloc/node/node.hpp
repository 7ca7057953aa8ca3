// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The onboard node's parts, shared by boundloc-node and the host's flight replay:
/// the configuration file, the scene (Problem template + assembler configuration)
/// built from it, and the per-frame pipeline (detection -> image points ->
/// assembler -> solver with a deadline -> domain and point estimate).
///
/// Configuration file (`boundloc-node 1`): text, one `key = value` per line, `#`
/// starts a comment, numbers separated by blanks. Numbers are decimals read outward
/// (formats/problem-v1.md, decimals): prior bounds lo down / hi up, base_position as
/// its enclosure, error bounds, speeds, rates and latencies up, min_landmark_depth_m
/// down; the other settings to nearest. The assembler's keys (base_node, max_age_ms,
/// max_latency_ms, camera_latency_ms, max_speed_mps, max_vertical_speed_mps,
/// max_angular_rate_rps, and for every robot of the team attitude_bound_rad, use_yaw,
/// yaw_bound_rad, altitude, altitude_bound_m, altitude_offset_m, range_bound_m) are
/// read by set_assembler_key() and documented, with their defaults, in
/// boundloc/platform/assembler_keys.hpp; the node's own keys (defaults in brackets):
///
///     boundloc-node 1
///     robot_id = 1                 # this robot's id
///     uwb_node = 1                 # its UWB node id [robot_id]
///     teammate = 2 2               # id uwb_node (one line per teammate)
///     base_position = x y z        # base antenna in W (m)
///     base_bound_m = 0.01          # per-axis survey bound of the base [0]
///     uwb_port = /dev/ttyUSB0 921600        # LinkTrack (nlink) port and baud
///     autopilot_port = /dev/ttyACM0 921600  # MAVLink: ATTITUDE/ALTITUDE in, VISION_POSITION_ESTIMATE and ODOMETRY out
///     coop_port = /dev/ttyUSB1 115200       # cooperative messages (both ways) [none]
///     coop_clock_drift_ppm = 100   # bound on the drift between this robot's clock and any
///                                  # teammate's (two crystals of +-50 ppm: 100), ppm [100]
///     coop_share_domain = 1        # send the own domain in each coop message and intersect
///                                  # teammates' (dilated over their age) into their priors [1]
///     coop_domain_max_age_ms = 1000  # teammates' domains older than this are not used [1000]
///     camera = folder:/data/frames          # frame source (see frame_source.hpp) [none]
///     camera_time = source | aligned        # frame time: the source's clock, or the first
///                                           # frame put at the first serial byte [source]
///     calibration = cam.yaml       # OpenCV calibration file
///     landmarks = map.txt          # boundloc-landmarks 1 file
///     camera_rotation = 0 -1 0 0 0 -1 1 0 0  # R_cam_robot, row-major [forward-looking]
///     camera_translation = 0 0 0   # t_cam_robot (m)
///     pixel_bound_px = 1.5         # detector corner bound [1.5]: an assumption, measured, not
///                                  # proved (0.139 px worst on the shared real photos against
///                                  # the library's references; p99 0.58 px, worst 2.6 px on
///                                  # rendered frames); >= 1.5 (1.0 with refine_edges). Measure
///                                  # yours: boundloc-corner-accuracy (integration guide, 10)
///     refine_edges = 0             # [0]
///     prior = xlo xhi ylo yhi zlo zhi rolllo rollhi pitchlo pitchhi yawlo yawhi  (all robots)
///     min_landmark_depth_m = 0.3   # camera depth of any landmark in view at a frame time [0.3]
///     image_rate_px_s = 900        # bound on the undistorted pixel speed of a landmark in view
///                                  # (own and teammates' cameras), px/s [derived, see build_scene]
///     frame_period_ms = 200        # camera frame period; one epoch per frame [200]
///     budget_fraction = 0.5        # solver deadline = fraction x frame period [0.5]
///     epsilon_m = 0.05   epsilon_yaw_rad = 0.02
///     max_outliers = 0             # q: the domain holds every pose that violates at most q
///                                  # bounds (solver.max_outliers, the q-relaxed solver) [0]
///     heading_offset_rad = 0       # yaw_W = h0 - yaw_NED
///     log = path | -               # epoch log (JSON lines) [-: stdout]
///     clock_offset_ms = 400        # test/replay setting: the node's clock is CLOCK_MONOTONIC
///                                  # + this (may be negative), so a hardware-in-the-loop replay
///                                  # gives each node process its own clock [0]
///     coop_key = <64 hex digits>   # team key of the cooperative link [none: unsigned]; or
///     coop_key_file = team.key     # a file holding the 64 hex digits (keep it out of logs)
///     coop_require_signed = 1      # with a key: drop unsigned teammates' frames [1]
///     coop_link_id = 0             # link id in this node's coop signatures [0]
///     mavlink_key = <64 hex digits>  # MAVLink v2 signing key of the autopilot link [none]; or
///     mavlink_key_file = ap.key
///     mavlink_require_signed = 1   # with a key: drop unsigned autopilot frames [1]
///     mavlink_link_id = 0          # link id in this node's MAVLink signatures [0]
///     horizontal_alert_limit_m = 2 # HPL above it raises the integrity flag [none]
///     vertical_alert_limit_m = 1   # VPL above it raises the integrity flag [none]
///     yaw_alert_limit_rad = 0.5    # yaw bound above it raises the integrity flag [none]
///     autopilot_out = both | vision_position_estimate | odometry  # messages per epoch [both]
///
/// With a key, every frame the node sends on that link is signed: link id, a 48-bit
/// timestamp of 10 µs since 2015-01-01 from the real-time clock (CLOCK_REALTIME, made
/// strictly increasing), and the first 6 bytes of HMAC-SHA-256 (coop) or of MAVLink's
/// SHA-256 (autopilot). Received signed frames must verify, and per stream their timestamp
/// must increase; a new stream's first one may be at most a minute behind this node's
/// real-time clock (MAVLink's rule), so the teammates' clocks must agree to within a minute.
/// The counts of unsigned, forged and replayed frames are in the node's status line.
///
/// camera_latency_ms (the exposure of a frame stamped t lies in [t - this, t]) is required
/// (> 0) for a live camera: V4L2 frames are stamped when read, after the exposure, and the
/// node refuses to start without it; 0 for replayed/aligned frames. Like max_latency_ms it
/// must be the same on every robot of the team (it also sizes the windows of teammates'
/// samples). max_angular_rate_rps bounds the body rate's norm; roll and yaw are widened
/// by it / cos(pitch) (Euler rates).
///
/// Unknown keys, missing required keys (robot_id, base_position, uwb_port,
/// autopilot_port, calibration, landmarks, prior) and unparsable values are
/// errors that name the line.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/landmark_map.hpp"
#include "boundloc/hal/clock.hpp"
#include "boundloc/integrity.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "boundloc/pipeline/image_rate.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"
#include "boundloc/solver.hpp"

namespace boundloc::node {

struct PortSpec {
  std::string path;
  std::uint32_t baud = 0;
  [[nodiscard]] bool given() const noexcept { return !path.empty(); }
};

struct Teammate {
  std::int32_t id = 0;
  std::uint32_t uwb_node = 0;
};

struct NodeConfig {
  std::int32_t robot_id = 0;
  bool robot_id_set = false;
  std::uint32_t uwb_node = 0;
  bool uwb_node_set = false;
  std::vector<Teammate> teammates;
  std::array<double, 3> base_position{};
  std::array<Interval, 3> base_position_box{};  ///< base_position's decimals read outward
  bool base_set = false;
  double base_bound_m = 0.0;
  PortSpec uwb_port, autopilot_port, coop_port;
  std::string camera, calibration, landmarks, log = "-";
  bool camera_time_aligned = false;
  std::array<double, 9> camera_rotation{0, -1, 0, 0, 0, -1, 1, 0, 0};
  std::array<double, 3> camera_translation{};
  double pixel_bound_px = 1.5;
  bool refine_edges = false;
  /// Detection only in the regions where the last domain puts the tags (1) or always in
  /// the whole frame (0); with regions, the whole frame every roi_full_frame_every frames
  /// (0: only when there is no domain or a predicted tag is missing).
  bool roi_enabled = true;
  int roi_full_frame_every = 10;
  int detector_threads = 1;  ///< AprilTag's worker threads, 1..8 (docs/integration-guide.md)
  std::array<double, 12> prior{};
  bool prior_set = false;
  /// The assembler's team keys (boundloc/platform/assembler_keys.hpp); robots, n_robots,
  /// self_index and image_rate_px_per_s are set by build_scene().
  pipeline::AssemblerConfig assembler;
  /// The assembler's robot keys, applied to every robot of the team (identity and prior
  /// are set by build_scene()).
  pipeline::RobotSensorConfig sensors;
  double min_landmark_depth_m = 0.3;
  bool image_rate_set = false;  ///< image_rate_px_s given: used instead of the derived bound
  double image_rate_px_s = 0.0;
  double frame_period_ms = 200, budget_fraction = 0.5;
  double epsilon_m = 0.05, epsilon_yaw_rad = 0.02;
  std::uint32_t max_outliers = 0;  ///< solver.max_outliers (q)
  double heading_offset_rad = 0.0;
  std::int64_t clock_offset_us = 0;         ///< clock_offset_ms: the node's clock is CLOCK_MONOTONIC + this
  bool coop_key_set = false;                ///< coop_key or coop_key_file given
  std::array<std::uint8_t, 32> coop_key{};  ///< the team key
  bool coop_require_signed = true;
  std::uint8_t coop_link_id = 0;
  bool mavlink_key_set = false;                ///< mavlink_key or mavlink_key_file given
  std::array<std::uint8_t, 32> mavlink_key{};  ///< the autopilot link's signing key
  bool mavlink_require_signed = true;
  std::uint8_t mavlink_link_id = 0;
  AlertLimits alert_limits;                                ///< the *_alert_limit_* keys
  bool send_vision_position = true, send_odometry = true;  ///< autopilot_out
  /// Solver deadline per frame, microseconds.
  [[nodiscard]] std::uint64_t deadline_us() const noexcept {
    return static_cast<std::uint64_t>(frame_period_ms * budget_fraction * 1000.0);
  }
};

/// Parses a configuration text; false and `error` ("line N: ...") on a bad line.
/// Relative file paths are resolved against `base_dir` (empty: as given).
bool parse_node_config(const std::string& text, const std::string& base_dir, NodeConfig& out, std::string& error);
/// Reads and parses a configuration file (relative paths against its folder).
bool load_node_config(const std::string& path, NodeConfig& out, std::string& error);

/// Landmark boxes (corners of every tag of the map: 4 per tag, at most kMaxLandmarks).
bool scene_landmarks(const camera::LandmarkMap& map, Problem& scene, std::string& error);

/// The Problem template (camera = undistorted pinhole of the calibration, base,
/// landmarks, robots with the prior, solver settings with the deadline) and the
/// assembler configuration of this robot and its teammates.
/// The image rate bound is image_rate_px_s when given, else derived by
/// image_rate_bound() (see image_rate_inputs()); 0 (image points used only at their
/// frame time) when no bound exists, e.g. for 1 m/s over 150 ms at 0.3 m depth.
/// The assembler configuration is cfg.assembler with one RobotSensorConfig per robot
/// (cfg.sensors with the robot's id, UWB node and the prior).
bool build_scene(const NodeConfig& cfg, const camera::CameraModel& cam, const camera::LandmarkMap& map, Problem& scene,
                 pipeline::AssemblerConfig& acfg, std::string& error);

/// Inputs of the derived image rate bound: fx, fy of the calibration; the field of view
/// |x|, |y| <= cam.domain_half_width (undistort_box keeps every undistorted point in that
/// square; infinite, so no bound, before check_injective()); the angular rate bound; the speed of
/// the optical centre, max_speed_mps + max_angular_rate_rps |camera_translation|;
/// min_landmark_depth_m; and max_age_us. It bounds this robot's camera: give
/// image_rate_px_s when teammates' image points come from cameras that move faster.
pipeline::ImageRateInput image_rate_inputs(const NodeConfig& cfg, const camera::CameraModel& cam);

}  // namespace boundloc::node
