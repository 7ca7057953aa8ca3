// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// What boundloc-replay does with the decoded stream: prints samples as JSON lines,
/// feeds the epoch assembler and writes one problem file (formats/problem-v1.md) per
/// epoch. Reusable: other tools (onboard node replay, solver runs) derive from
/// PipelineObserver and override on_problem().
///
/// The "assembler" configuration entry (JSON): the replay's own keys self_robot (required),
/// epoch_period_ms [100] and robots (1..kMaxRobots entries, each with id (required) and
/// uwb_node [id]), plus the assembler keys of boundloc/platform/assembler_keys.hpp (the
/// node's, with the same reading and defaults): team keys at the top level, robot keys in
/// a robot's entry or at the top level for every robot. Unknown keys are errors.
/// ```
/// {"self_robot": 1, "base_node": 0, "epoch_period_ms": 100, "max_age_ms": 200,
///  "max_latency_ms": 5, "max_speed_mps": 2, "max_vertical_speed_mps": 1,
///  "max_angular_rate_rps": 1, "coop_clock_drift_ppm": 100,
///  "robots": [{"id": 1, "uwb_node": 1, "attitude_bound_rad": 0.02, "use_yaw": false,
///              "yaw_bound_rad": 0.2, "altitude": "range_down" | "local_up" | "relative" |
///              "ground_clearance", "altitude_bound_m": 0.05, "altitude_offset_m": 0,
///              "range_bound_m": 0.1}]}
/// ```
/// Robot priors come from the scene's robots (same ids).
///
/// Truth. A problem file carries the recorded truth at its epoch time: the truth sample
/// recorded at that time if there is one, else the linear interpolation of the two
/// samples around it (roll, pitch and yaw along the shorter arc, yaw wrapped to
/// [-pi, pi]), per robot and component present in both. An epoch before the first or
/// after the last truth sample carries none. A file is written once the truth stream has
/// passed its epoch (or at the end of the replay, or when kMaxPendingEpochs are waiting).
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "boundloc/pipeline/epoch_assembler.hpp"
#include "boundloc/problem.hpp"
#include "replay.hpp"

namespace boundloc::replay {

/// Parses the assembler entry against the scene; false and err on a bad field.
bool parse_assembler_config(const std::string& json_text, const Problem& scene, pipeline::AssemblerConfig& cfg,
                            std::uint64_t& epoch_period_us, std::string& err);

/// A problem as a problem-v1 JSON document (sim::problem_to_json, the shared writer);
/// when truth (a recorded truth document {"robots": [{"id", "x", ...}]}) is given,
/// each robot gets the truth entry with its id, its pose components copied as recorded.
nlohmann::json problem_to_json(const Problem& p, const nlohmann::json* truth = nullptr);

/// The truth document at t_us from recorded truth documents (times strictly increasing),
/// as described in the file comment; nullopt outside the recorded span.
std::optional<nlohmann::json> truth_at(const std::deque<std::pair<std::uint64_t, nlohmann::json>>& samples,
                                       std::uint64_t t_us);

/// Problem files that may wait for the truth after their epoch (beyond: written without).
inline constexpr std::size_t kMaxPendingEpochs = 1000;

/// One decoded sample as a JSON object (for the line output).
nlohmann::json sample_json(const hal::AttitudeSample& s);
nlohmann::json sample_json(const hal::AltitudeSample& s);
nlohmann::json sample_json(const hal::RangeSample& s);
nlohmann::json sample_json(const hal::PositionSample& s);

class PipelineObserver : public ReplayObserver {
 public:
  /// samples_out may be null (no sample lines); problem_dir empty = no problem files;
  /// scene and cfg absent (nullptr) = no epoch assembly.
  PipelineObserver(std::FILE* samples_out, std::string problem_dir, const Problem* scene,
                   const pipeline::AssemblerConfig* cfg);
  void on_attitude(const hal::AttitudeSample& s) noexcept override;
  void on_altitude(const hal::AltitudeSample& s) noexcept override;
  void on_range(const hal::RangeSample& s) noexcept override;
  void on_position(const hal::PositionSample& s) noexcept override;
  void on_image_point(const hal::ImagePointSample& s) noexcept override;
  void on_coop(const codec::CoopMessage& m, std::uint64_t t_rx_us) noexcept override;
  void on_truth(std::uint64_t t_us, const std::string& json) override;
  void on_epoch(std::uint64_t t_epoch_us) override;
  /// Writes the problem files still waiting for the truth.
  void on_end() override;
  /// Called with every assembled problem at its epoch; the default queues problem-NNNNNN.json,
  /// written with the truth at t_epoch_us once it is known (see the file comment).
  virtual void on_problem(std::uint64_t t_epoch_us, const Problem& p, pipeline::AssembleStatus st);

  [[nodiscard]] std::uint64_t samples() const noexcept { return n_samples_; }
  [[nodiscard]] std::uint64_t problems_written() const noexcept { return n_problems_; }
  [[nodiscard]] std::uint64_t epochs() const noexcept { return n_epochs_; }
  [[nodiscard]] const pipeline::EpochAssembler* assembler() const noexcept { return assembler_.get(); }

 private:
  void line(const nlohmann::json& j) noexcept;
  /// Writes the waiting files whose truth is known (all of them when at_end).
  void flush(bool at_end);
  std::FILE* out_;
  std::string dir_;
  std::unique_ptr<pipeline::EpochAssembler> assembler_;
  std::unique_ptr<Problem> work_;
  std::deque<std::pair<std::uint64_t, nlohmann::json>> truths_;   ///< recorded truth, by time
  std::deque<std::pair<std::uint64_t, nlohmann::json>> pending_;  ///< epoch time, problem without truth
  std::uint64_t n_samples_ = 0, n_problems_ = 0, n_epochs_ = 0;
  std::uint64_t last_written_us_ = 0;  ///< epoch time of the last file written
};

}  // namespace boundloc::replay
