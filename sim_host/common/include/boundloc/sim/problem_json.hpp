// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Reading and writing problem files and writing result files (formats/problem-v1.md),
/// host side. The reader never reads `truth`; it accepts every field of the format,
/// ignores unknown ones, and rejects malformed input with the path of the offending
/// field. The writer is the one problem writer of the host tools (boundloc-sim export,
/// boundloc-replay, the flight tools).
#include <chrono>
#include <cstdint>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "boundloc/hal/clock.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"

namespace boundloc::sim {

/// Why a problem could not be read: the JSON path of the field and what is wrong.
struct ReadError {
  std::string field;    ///< e.g. "robots[1].image_points[0].u"
  std::string message;  ///< e.g. "reversed interval [3, 2]"
  [[nodiscard]] std::string text() const { return field.empty() ? message : field + ": " + message; }
};

/// Parses problem JSON text into p; false (and err) when malformed or meaningless.
/// Interval bounds are read outward from their decimal text (lo down, hi up; a point
/// such as [0.1, 0.1] becomes the one-ulp interval around 0.1); other numbers to nearest.
/// Never throws; err is printable ASCII (other bytes of the input appear as \xNN).
/// Solver defaults: epsilon_yaw = epsilon (as radians), max_boxes 0, deadline_ms 0,
/// max_outliers 0 (an integer >= 0 when given).
[[nodiscard]] bool parse_problem(const std::string& text, Problem& p, ReadError& err);

/// Reads a problem file; false (and err, field "" for I/O and syntax errors) on failure.
[[nodiscard]] bool read_problem_file(const std::string& path, Problem& p, ReadError& err);

/// The truth poses of a problem file, by robot index (for evaluation tools only; the
/// solver never sees them). n_found counts the robots that had one.
bool read_truth(const nlohmann::json& doc, std::array<Pose, kMaxRobots>& truth, std::array<bool, kMaxRobots>& has);

/// The problem-v1 document of p: every field of the format, `image_points` and
/// `inter_ranges` always (possibly empty), `range_to_base` when the robot has one,
/// `solver.max_outliers` when not 0,
/// `solver.deadline_ms` as a floating-point number of milliseconds (deadline_us / 1000,
/// exact for every deadline below 2^53 µs). Numbers are JSON numbers that nlohmann's
/// dump() prints in the shortest form that reads back to the same double, so
/// parse_problem() of the dump gives back the same Problem, except that the reader takes
/// interval bounds outward: a bound whose shortest decimal lies strictly inside its
/// interval comes back one ulp outward (never inward). `truth[k]`, when present,
/// is written as `robots[k].truth` (robot index order, all six components); robots
/// beyond truth.size() get no truth.
[[nodiscard]] nlohmann::json problem_to_json(const Problem& p, std::span<const Pose> truth = {});

/// The result document: status ok / empty / error, robots, stats (solve_ms given), and
/// with solver.max_outliers > 0 the format's `outliers` (Result::outliers, possibly empty).
/// Extra fields beside the format's: `solver_status`, per robot `boxes_merged` and
/// `yaw_ambiguous` (the hull's yaw arc is wider than pi/2: the yaw of `center` and
/// `refined` is then no heading to steer by). Yaw intervals are arcs: the hull's is the
/// smallest one found to hold every box, stated with its midpoint nearest 0, and may
/// lie beyond +-pi; compare a truth with it modulo 2 pi.
[[nodiscard]] nlohmann::json result_to_json(const Problem& p, const Result& r, double solve_ms);

/// An error result document with a message.
[[nodiscard]] nlohmann::json error_result_json(const std::string& message);

}  // namespace boundloc::sim
