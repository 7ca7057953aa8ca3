// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Which bounds of an epoch's problem the recording's fault labels (flight.hpp FaultLabel,
/// metadata "boundloc.faults") may violate, and whether an epoch's guarantee holds by the
/// labels (at most q such bounds, no tracked history from an epoch beyond q, and no
/// teammate's epoch beyond q whose shared domain it may use). Shared by
/// the in-process team replay (team_replay.cpp) and the harness that runs one boundloc-node
/// process per UAV (tests/integration/team), which reads the problem's measurements back
/// from each node's epoch log ("inputs", node::epoch_json).
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"
#include "boundloc/tracker.hpp"
#include "flight.hpp"

namespace boundloc::flight {

/// The measurements of one epoch's problem that a fault label can name.
struct EpochInputs {
  std::vector<std::int32_t> base_ranges;                            ///< robots with a range to the base
  std::vector<std::pair<std::int32_t, std::int32_t>> inter_ranges;  ///< robot pairs with a range
  std::vector<std::pair<std::int32_t, std::int32_t>> image_points;  ///< (robot, landmark id) per point
};
EpochInputs inputs_of(const Problem& p);

/// True when label f's window, extended by hold_us after its end, covers log time t_us.
bool covers(const FaultLabel& f, std::uint64_t t_us, std::uint64_t hold_us);
/// Bounds of an epoch's problem that a fault active at t_us may violate.
std::size_t labelled_bounds(const std::vector<FaultLabel>& faults, const EpochInputs& in, std::uint64_t t_us,
                            std::uint64_t hold_us);
std::size_t labelled_bounds(const std::vector<FaultLabel>& faults, const Problem& p, std::uint64_t t_us,
                            std::uint64_t hold_us);
/// True when a label active at t_us covers the named outlier.
bool label_covers(const std::vector<FaultLabel>& faults, const MeasurementId& m, std::uint64_t t_us,
                  std::uint64_t hold_us);
/// What the radio model does with one cooperative frame from robot `from` to robot `to`
/// sent at log time t_us: lost in a labelled coop_link_loss window (robot 0: every link),
/// lost at random (probability loss), or delivered after delay_ms = latency_ms +
/// jitter_ms x U[0, 1). Draws two uniforms from rng whatever the outcome, so the sequence
/// does not depend on the labels. Shared by the in-process replay and the node harness.
enum class LinkFate { LostInWindow, LostAtRandom, Delivered };
LinkFate radio_fate(const std::vector<FaultLabel>& faults, std::int32_t from, std::int32_t to, std::uint64_t t_us,
                    double latency_ms, double jitter_ms, double loss, std::mt19937& rng, double& delay_ms);
/// The labels of a recording's "boundloc.faults" "faults" entry (nullptr: none).
bool parse_faults(const char* text, std::vector<FaultLabel>& out, std::string& err);

/// Whether an epoch is beyond q by the labels: more than q labelled bounds, or its domain
/// was carried by the tracker (path Tracked or Relaxed) from an epoch beyond q.
inline bool epoch_over_q(std::size_t labelled, std::uint32_t q, bool tracking, TrackPath path, bool previous_over_q) {
  const bool carried = tracking && (path == TrackPath::Tracked || path == TrackPath::Relaxed);
  return labelled > q || (carried && previous_over_q);
}

/// Whether a teammate's epoch beyond q (element with t_us and over_q, in time order) at or
/// before t_us, and at most window_us (the shared domain's age limit + the label hold)
/// earlier, may have narrowed the epoch at t_us through its shared domain.
template <class Epochs>
bool teammate_over_q(const Epochs& teammate, std::uint64_t t_us, std::uint64_t window_us) {
  for (auto it = teammate.rbegin(); it != teammate.rend(); ++it) {
    if (it->t_us + window_us < t_us) break;
    if (it->t_us <= t_us && it->over_q) return true;
  }
  return false;
}

}  // namespace boundloc::flight
