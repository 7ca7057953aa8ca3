// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The simulation study as a whole: runs the campaigns, prints each table beside the
/// paper's, writes the SVG figures and the Markdown report (docs/report/).
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "boundloc/sim/campaign.hpp"
#include "boundloc/sim/markdown.hpp"
#include "boundloc/sim/shard.hpp"

namespace boundloc::sim {

/// Campaigns 1-6 of issue 4, sharing results (campaign 4 reuses 2 and 3, 5 reuses 2).
class Study {
 public:
  /// Figures are written to fig_dir (created if needed); `out` receives the console text.
  Study(CampaignOptions opt, std::string fig_dir, std::FILE* out = stdout);

  void single();      ///< campaign 1: table I left, figure 3
  void coop();        ///< campaign 2: table I right, figure 4
  void reduced();     ///< campaign 3: table II, figure 5, two-part domains
  void estimates();   ///< campaign 4: tables III and IV, figure 6
  void timing();      ///< campaign 5: epsilon 30 mm and 60 mm
  void trajectory();  ///< campaign 6: table V, figure 8, empty epochs
  void joint();       ///< campaigns 2 and 3 again with the paper's joint SIVIA (comparison)
  void
  tracking();  ///< campaign 6 tracked (tracker.hpp) against every epoch alone, with dropouts and occlusions; figure 9
  void outliers();    ///< campaign 8: q-relaxed solving, clean and with one corrupted measurement (outliers.cpp)
  void validation();  ///< the validation campaign (validation.hpp): opt.flights flights under fault models

  /// Shards or merges the runs through `ledger` (which outlives the Study); by default every
  /// run is computed here. A shard computes its runs and writes no report (write the
  /// ledger); a merge computes none and reads them from the ledger.
  void use(RunLedger& ledger) noexcept { ledger_ = &ledger; }

  /// Guarantee violations over every configuration run so far (must be 0).
  [[nodiscard]] std::size_t violations() const noexcept { return violations_; }
  /// Configurations solved so far.
  [[nodiscard]] std::size_t configurations() const noexcept { return configs_; }
  /// The report so far, with a header (geometry, sensors, command, wall time).
  [[nodiscard]] Markdown report(const std::string& command, double wall_s) const;

  /// Outcomes of a campaign already run (for tests): "single", "coop", "reduced", "coop60",
  /// "coop_joint", "reduced_joint".
  [[nodiscard]] const std::vector<Outcome>* outcomes(const std::string& name) const;

 private:
  const std::vector<Outcome>& run(const std::string& name, CampaignKind kind, double eps_m, bool estimates,
                                  const std::vector<bool>& keep, std::vector<Config>* configs_out = nullptr,
                                  SearchMode mode = SearchMode::Decoupled);
  /// Fills out[i] for every run: computes this process's share (compute(i, out[i]), in
  /// parallel unless told), or reads it back from the merge's ledger.
  template <class T, class F>
  void runs(const std::string& name, std::vector<T>& out, F compute, bool parallel = true);
  [[nodiscard]] bool shard_only() const noexcept { return ledger_->mode() == RunLedger::Mode::Shard; }
  /// A wall-clock value as text, "-" without opt.wallclock.
  [[nodiscard]] std::string wall(double v, int digits) const;
  void check(const std::string& name, const std::vector<Outcome>& out);
  void section(const std::string& title);
  /// Campaign 7's robot-epochs by landmarks in view (issue 15): a table and figure 9.
  void visibility_table(const std::vector<std::vector<TrackingEpoch>>& flights, const char* const* names);
  /// A table (text starting with a newline) into the report and on stdout.
  void emit_table(const std::string& t);
  std::string fig(const std::string& file) const;

  CampaignOptions opt_;
  std::string fig_dir_;
  std::FILE* out_;
  Markdown body_;
  std::map<std::string, std::vector<Outcome>> results_;
  std::map<std::string, std::vector<Config>> configs_by_;
  std::size_t violations_ = 0;
  std::size_t configs_ = 0;
  std::vector<std::string> checks_;  // one line per campaign: configurations, violations
  RunLedger own_ledger_;
  RunLedger* ledger_ = &own_ledger_;
};

}  // namespace boundloc::sim
