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
#include <vector>

#include <nlohmann/json.hpp>

#include "boundloc/hal/clock.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"
#include "boundloc/tracker.hpp"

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

/// A sequence file (formats/problem-v1.md, "Sequences"): the epochs of one flight in
/// time order and each robot's motion bounds.
struct Sequence {
  std::vector<MotionBounds> motion;  ///< `motion`, in file order (velocity intervals unused)
  std::vector<double> t_s;           ///< each epoch's `t_s`, strictly increasing
  std::vector<Problem> epochs;       ///< each epoch's problem
  /// Each epoch's truth poses by robot index and which robots have one (evaluation only).
  std::vector<std::array<Pose, kMaxRobots>> truth;
  std::vector<std::array<bool, kMaxRobots>> has_truth;
  /// Epoch k's time in whole microseconds after epoch 0 (rounded to nearest: the tracker
  /// widens every elapsed time by 1 µs for it).
  [[nodiscard]] std::uint64_t t_us(std::size_t k) const;
};

/// True when the JSON text's top-level `format` is "boundloc-sequence/1" (a cheap look;
/// false for anything unparsable).
[[nodiscard]] bool is_sequence_text(const std::string& text);

/// Parses sequence JSON text; false (and err, with the field's full path such as
/// "epochs[3].robots[0].prior.x") when malformed or meaningless. Each epoch is read as a
/// problem (its `format` may be omitted); `t_s` must be finite and strictly increasing;
/// `motion` entries need `id` (unique) and the three bounds, finite and >= 0. Never throws.
[[nodiscard]] bool parse_sequence(const std::string& text, Sequence& s, ReadError& err);

/// Reads a sequence file; false (and err, field "" for I/O and syntax errors) on failure.
[[nodiscard]] bool read_sequence_file(const std::string& path, Sequence& s, ReadError& err);

/// The boundloc-sequence/1 document of epochs with their times and truths (truth[k] by
/// robot index, may be empty), and the motion bounds. Each epoch as problem_to_json()
/// writes it, with `t_s`.
[[nodiscard]] nlohmann::json sequence_to_json(std::span<const MotionBounds> motion, std::span<const double> t_s,
                                              std::span<const Problem> epochs,
                                              std::span<const std::vector<Pose>> truth = {});

/// One epoch's entry of a boundloc-sequence-result/1 document: result_to_json() with
/// `t_s` and the extra field `track` (to_string(TrackPath): alone, tracked, violation, ...).
[[nodiscard]] nlohmann::json sequence_epoch_json(const Problem& p, const Result& r, double solve_ms, double t_s,
                                                 TrackPath path);

/// The boundloc-sequence-result/1 document of the epochs' entries, in order.
[[nodiscard]] nlohmann::json sequence_result_json(nlohmann::json epochs);

}  // namespace boundloc::sim
