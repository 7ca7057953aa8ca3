// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The validation campaign (issue 16, docs/campaigns.md): many flights of the trajectory
/// campaign, each with its own seed and a fault model (camera dropouts, gross outliers), every
/// epoch solved alone with q = 0, alone q-relaxed with q = 1, and tracked. Estimates how often
/// a domain misses the truth when more than q bounds are violated, and the tracker's
/// availability and widths under each fault model. One flight is one run of a shard.
#include <array>
#include <cstdint>

#include "boundloc/sim/campaign.hpp"
#include "boundloc/sim/shard.hpp"

namespace boundloc::sim {

/// Fault model of a flight: flight f has model f mod 4.
enum class FaultModel : std::uint8_t { Nominal, Dropouts, Outliers, DropoutsOutliers };
inline constexpr std::size_t kFaultModels = 4;
[[nodiscard]] const char* to_string(FaultModel m) noexcept;

/// One way of solving the epochs (alone q = 0, alone q = 1, tracked), summed over a flight.
/// Classes: robot-epochs whose epoch has 0, 1, or 2 and more measurements beyond their bound.
struct WayStats {
  std::array<std::uint64_t, 3> robot_epochs{}, empty{}, missed{};  ///< missed: a domain without the truth
  std::uint64_t available = 0;                  ///< robot-epochs with a domain of at most 1 m in x and y
  std::uint64_t with_domain = 0;                ///< robot-epochs with a domain (the widths' count)
  double sum_wx = 0, sum_wy = 0, sum_wyaw = 0;  ///< m, m, rad over the robot-epochs with a domain
  std::uint64_t guarantee_violations = 0;       ///< empty or missed although the guarantee's premise held
};

inline constexpr std::size_t kWays = 3;  ///< alone q = 0, alone q = 1, tracked (q = 0)

/// One flight of the validation campaign.
struct FlightStats {
  FaultModel model = FaultModel::Nominal;
  std::uint64_t epochs = 0;
  std::uint64_t outliers = 0;  ///< injected outliers over the flight
  std::array<WayStats, kWays> ways{};
  double ms = 0;  ///< wall time of the flight's solves (wall-clock)
};

/// Flies flight `index` of the campaign (seeded by opt.seed and index; sequential).
[[nodiscard]] FlightStats run_validation_flight(const CampaignOptions& opt, std::size_t index);

void write_record(RecordWriter& w, const FlightStats& f);
bool read_record(RecordReader& r, FlightStats& f);

}  // namespace boundloc::sim
