// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The flight replay's figure: top view of the arena with the per-epoch (x, y) domains,
/// truth and estimates of every robot, then robot 1's x(t) and y(t).
#include <cstdint>
#include <string>
#include <vector>

namespace boundloc::flight {

/// One epoch of the replay as the figure and the summary see it.
struct EpochRecord {
  std::uint64_t t_us = 0;
  struct R {
    std::int32_t id = 0;
    bool empty = true, have_truth = false, inside = true;
    double h[6][2]{};  ///< hull, [component][lb, ub] (x, y, z, roll, pitch, yaw)
    double est[6]{};   ///< point estimate (refined, else the hull's centre)
    double truth[6]{};
  };
  std::vector<R> robots;
};

struct FigureTag {
  std::uint32_t id = 0;
  double x = 0, y = 0;
};

/// What the figure draws besides the epochs.
struct FigureScene {
  std::vector<FigureTag> tags;
  double base_x = 0, base_y = 0;  ///< UWB base anchor
  /// The arena: x and y range of the robots' priors. A domain covering it has not been
  /// narrowed at all (e.g. a teammate before its first message): it is not drawn and its
  /// "estimate", the arena's centre, is no estimate.
  double arena[2][2] = {{0, 0}, {0, 0}};
  bool use_deadline = true;
};

/// True when the robot's (x, y) hull covers the whole arena.
[[nodiscard]] bool covers_arena(const EpochRecord::R& r, const FigureScene& scene);
/// True when the epoch has a point estimate worth drawing: a non-empty domain narrower
/// than the arena, with a finite estimate.
[[nodiscard]] bool has_estimate(const EpochRecord::R& r, const FigureScene& scene);

/// The SVG text of the figure.
[[nodiscard]] std::string flight_figure_svg(const std::vector<EpochRecord>& epochs, const FigureScene& scene);

}  // namespace boundloc::flight
