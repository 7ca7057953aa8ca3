// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The team as real processes: one boundloc-node process per UAV of a team flight
/// recording (boundloc-flight-gen), each with its own pseudo-terminals (UWB LinkTrack,
/// MAVLink autopilot, cooperative radio), its own camera's frames (a folder, camera_time =
/// aligned) and its own clock (clock_offset_ms = the robot's recorded clock_offset_us), all
/// fed from the recording at its recorded pace (slowdown S: S times slower). The harness
/// carries each node's cooperative frames to every other node through a radio model
/// (latency + jitter x U[0, 1), random loss, the labelled coop_link_loss windows; frames
/// kept whole and in order per receiver). Then SIGTERM, and each node's epoch log.
/// Used by the main job (boundloc-team-replay) and tests/integration/team.
///
/// The report (team_nodes_summary()) reads each node's epoch log back: line k is its frame
/// k's epoch; the bounds a labelled fault may violate are counted on the problem's inputs
/// the log lists, with the team replay's rules (fault_labels.hpp, team.hpp).
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "boundloc/platform/serial_port.hpp"
#include "flight.hpp"
#include "team.hpp"

namespace boundloc::flight {

/// The radio model of the cooperative links (recorded time; played S times slower).
struct RadioModel {
  double latency_ms = 20.0, jitter_ms = 10.0, loss = 0.02;
  std::uint32_t seed = 1;
};

struct TeamNodesOptions {
  std::string node_exe;               ///< the boundloc-node executable
  std::vector<std::string> emulator;  ///< words run before it (e.g. qemu-aarch64), none: native
  double seconds = 0.0;               ///< of the flight played (0: all of it)
  double slowdown = 1.0;              ///< played this many times slower than recorded (>= 1)
  bool pgm_frames = false;            ///< frames decoded to PGM (nodes built without imgcodecs)
  bool own_clocks = true;             ///< each node on its robot's recorded clock offset
  bool alone = false;                 ///< every node without teammates (no teammate lines, no coop port)
  RadioModel radio;
  std::string work_dir;                              ///< the nodes' folders go under it (empty: the temp folder)
  bool keep = false;                                 ///< keep the nodes' folders
  std::function<void(const std::string&)> progress;  ///< a line now and then (empty: quiet)
};

/// One UAV: its streams, its node process and what it logged.
struct NodeProcess {
  std::int32_t id = 0;
  std::string uwb_topic, ap_topic, cam_topic;
  std::string dir;
  platform::PtyPair uwb, ap, coop;
  int pid = -1;
  std::int64_t clock_offset_us = 0;       ///< the node's clock - the recording's
  std::vector<std::uint64_t> frame_t_us;  ///< recorded times of its frames, in order
  std::uint32_t q = 0;
  double max_age_ms = 0, max_latency_ms = 0, frame_period_ms = 0;  ///< recorded time
  double hal_m = 0, val_m = 0;                                     ///< alert limits
  bool share_domain = true;                                        ///< coop_share_domain
  std::uint64_t domain_max_age_us = 0;                             ///< coop_domain_max_age_ms
  int status = -1;                                                 ///< exit status (128 + signal)
  std::string log, err;
  // Radio statistics (frames this node sent, and their fate per receiver).
  std::size_t sent = 0, lost_window = 0, lost_random = 0, delivered = 0, decoded_sent = 0;
};

struct TeamNodesRun {
  std::deque<NodeProcess> nodes;  ///< (ptys do not move)
  std::vector<FaultLabel> faults;
  std::map<std::uint64_t, std::map<std::int32_t, std::array<double, 6>>> truth;  ///< recorded time -> robot -> pose
  std::uint64_t t0 = 0;                                                          ///< recorded time of the first message
  double played_s = 0.0;                                                         ///< seconds of the flight played
  double wall_s = 0.0;
};

/// Plays a team flight into one node process per UAV; false and err on bad input (the
/// recording, its metadata) or when the processes cannot be set up.
bool run_team_nodes(const std::string& mcap_path, const TeamNodesOptions& opt, TeamNodesRun& run, std::string& err);

/// The per-robot report of a run (TeamSummary; alone fields unset): per frame epoch the
/// labelled bounds, the verdict beyond q, the truth check, hull, estimate, protection
/// levels, named outliers against the labels; the teammates' clock offsets of the last
/// epoch in assembler_line. False and err when a log is not what the node writes.
bool team_nodes_summary(const TeamNodesRun& run, const TeamNodesOptions& opt, TeamSummary& out, std::string& err);

/// The last bound a node logged on a teammate's clock offset (teammate - own, seconds);
/// false when it never had one.
bool last_clock_bound(const NodeProcess& n, std::int32_t teammate, double& lo_s, double& hi_s);

}  // namespace boundloc::flight
