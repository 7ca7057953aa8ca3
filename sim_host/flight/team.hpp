// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The in-process team replay (boundloc-team-replay --in-process; the main job runs node
/// processes instead, team_nodes.hpp): every UAV of a team flight
/// recording (boundloc-flight-gen) runs its own node::Node, fed from its own recorded
/// streams through ptys and the real drivers (replay::Replayer) on its own clock (log time
/// + the robot's clock_offset_us), and from its own camera frames. The nodes exchange
/// their cooperative messages (EpochAssembler::own_message, encoded and decoded by the coop
/// codec) through a radio link model: each message leaves send_after_ms after its frame,
/// and reaches each teammate after latency + jitter x U[0, 1), or is lost (loss
/// probability, and every message inside a labelled coop_link_loss window). The air is an
/// in-process time-ordered queue; at its delivery time a frame is written into the
/// receiver's radio UART, a pty pair per node read by the real serial driver
/// (platform::PosixSerialPort at the coop_port baud), then decoded by the coop codec. The
/// nodes run in one process, one after the other: a step short of one process per node.
///
/// Per robot it checks every epoch's domain against the recorded truth and counts, from
/// the fault labels (metadata "boundloc.faults", flight.hpp FaultLabel), the bounds of that
/// epoch's problem that a fault may violate: a uwb_nlos range or a tag_survey tag's image
/// points present in the problem while the fault's window, extended by the time a sample
/// may stay in use (label_hold_us()), covers the epoch. An epoch with at most q (the
/// node's max_outliers) such bounds must hold the truth; the others are listed. A tracked
/// node carries its domain: an epoch after one with more than q is counted with it until
/// the node solves alone again (TrackPath Alone, Reinit); and a teammate's epoch beyond q
/// counts for the epochs that may use its shared domain.
#include <cstdint>
#include <string>
#include <vector>

#include "flight.hpp"

namespace boundloc::flight {

struct TeamOptions {
  bool use_deadline = true;     ///< solver deadline from each node's configuration (else none: deterministic)
  std::string svg_path;         ///< figure: domains along the trajectory and protection levels (empty: none)
  std::string epochs_path;      ///< JSON lines, one per robot and epoch (empty: none)
  double send_after_ms = 60.0;  ///< a node's message leaves this long after its frame
  double latency_ms = 20.0, jitter_ms = 10.0, loss = 0.02;  ///< the radio link
  std::uint32_t link_seed = 1;
  bool alone = true;  ///< also run every robot without teammates (the cooperation gain)
};

/// One robot's epoch as the team report sees it.
struct TeamEpoch {
  std::uint64_t t_us = 0;  ///< log clock
  bool have_image = false, empty = true, have_truth = false, inside = false;
  std::size_t tags = 0;
  std::size_t labelled = 0;  ///< bounds of the epoch's problem that a labelled fault may violate
  /// labelled > q here, or in an earlier epoch whose domain the tracker carried into this
  /// one (no alone solve or reinit since), or in a teammate's epoch whose shared domain may
  /// narrow this one (within domain_max_age_us + label_hold_us()): the epoch's guarantee
  /// does not hold by the labels.
  bool over_q = false;
  std::size_t named = 0, named_labelled = 0;  ///< Result::outliers, and those a label covers
  double h[6][2]{}, est[6]{}, truth[6]{};
  double hpl = 0, vpl = 0;
  bool flag = true;
  bool alone_empty = true;  ///< the same robot without teammates
  double alone_h[2][2]{};
};

struct TeamRobot {
  std::int32_t id = 0;
  std::uint32_t q = 0;
  double hal_m = 0, val_m = 0;
  std::vector<TeamEpoch> epochs;
  std::string assembler_line;  ///< the node's assembler counters and teammates' clock offsets at the end
};

struct TeamSummary {
  std::vector<std::string> warnings;
  std::vector<FaultLabel> faults;
  std::vector<TeamRobot> robots;
  std::size_t link_sent = 0, link_lost_window = 0, link_lost_random = 0, link_delivered = 0, link_decoded = 0;
  std::size_t link_pty_errors = 0;  ///< frames a radio pty did not carry whole (0 expected)
  std::vector<std::string> device_lines;
};

/// Time a faulty sample may stay in an epoch's problem after its fault window ends:
/// max_age + max_latency + the link's worst delay + one frame period.
std::uint64_t label_hold_us(const TeamOptions& opt, double max_age_ms, double max_latency_ms, double frame_period_ms);

/// Replays a team flight recording; false and err on bad input.
bool replay_team(const std::string& mcap_path, const TeamOptions& opt, TeamSummary& out, std::string& err);

/// The team's figure (SVG): per robot x(t), y(t) domains with the truth and the fault
/// windows shaded, and the horizontal protection level against the alert limit.
std::string team_figure_svg(const TeamSummary& s);

}  // namespace boundloc::flight
