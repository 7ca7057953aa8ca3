// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Sharded campaigns: shard K of N computes a deterministic share of a campaign's runs
/// (every run's seed comes from the campaign seed and the run's index, never from N or the
/// threads) and writes them to a partial result file; a merge reads every shard's file back
/// and the Study writes exactly the report of the unsharded run. Format: docs/campaigns.md.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "boundloc/interval.hpp"
#include "boundloc/sim/campaign.hpp"
#include "boundloc/sim/tracking.hpp"

namespace boundloc::sim {

/// Shard k of n, 1 <= k <= n.
struct ShardSpec {
  std::size_t k = 1;
  std::size_t n = 1;
};

/// Parses "K/N" (1 <= K <= N <= 100000); empty on success, else why not.
[[nodiscard]] std::string parse_shard(const std::string& text, ShardSpec& out);

/// One run's outcome as text: space-separated tokens, doubles as hex floats (exact).
class RecordWriter {
 public:
  void u(std::uint64_t v);
  void i(std::int64_t v);
  void b(bool v) { u(v ? 1 : 0); }
  void d(double v);
  void iv(const Interval& v) {
    d(v.lb());
    d(v.ub());
  }
  [[nodiscard]] const std::string& str() const noexcept { return s_; }

 private:
  std::string s_;
};

/// Reads what RecordWriter wrote; the first failure names its field, later reads fail too.
class RecordReader {
 public:
  explicit RecordReader(std::string_view text) : s_(text) {}
  bool u(const char* field, std::uint64_t& v, std::uint64_t max = ~std::uint64_t{0});
  bool i(const char* field, std::int64_t& v);
  bool b(const char* field, bool& v);
  bool d(const char* field, double& v);
  bool iv(const char* field, Interval& v);
  /// A count (of robots, boxes, epochs) at most max.
  bool count(const char* field, std::size_t& v, std::size_t max);
  /// True when every token was read and nothing failed; else error() says why.
  [[nodiscard]] bool done();
  [[nodiscard]] const std::string& error() const noexcept { return err_; }

 private:
  bool token(const char* field, std::string_view& t);
  std::string_view s_;
  std::size_t pos_ = 0;
  std::string err_;
};

/// What identifies a partial result file: a merge takes only files that agree on all but k.
struct PartialHeader {
  std::string campaign;  ///< the command: single, coop, ..., all, validation
  std::uint64_t seed = 0;
  std::string options;  ///< result_options() of the run
  std::string version;  ///< library version and git describe (build_version())
  std::string build;    ///< hash of the executable that computed it (build_id())
  ShardSpec shard;
};

/// The options that change a campaign's results or report, as "key=value ..." (not threads,
/// progress: they never change a number but the wall-clock ones).
[[nodiscard]] std::string result_options(const CampaignOptions& opt);
/// Reads result_options() back into opt; empty on success, else why not.
[[nodiscard]] std::string parse_result_options(const std::string& text, CampaignOptions& opt);
/// "boundloc <version> (<git describe at configure time>)".
[[nodiscard]] std::string build_version();
/// FNV-1a of the running executable (/proc/self/exe), 16 hex digits; "unknown" without it.
[[nodiscard]] std::string build_id();

/// The runs of a campaign: which ones this process computes (all of them, a shard's share,
/// or none when merging), the records a shard writes and the records a merge read back.
/// Runs are numbered over the whole command in the order the Study asks for them; shard k
/// of n computes run r when (r + r / n) mod n = k - 1: each round of n runs is rotated by
/// one, so a cost that repeats with the run number (the validation's fault model, f mod 4)
/// spreads over the shards.
class RunLedger {
 public:
  enum class Mode : std::uint8_t { All, Shard, Merge };

  RunLedger() = default;  ///< Mode::All
  explicit RunLedger(ShardSpec shard) : mode_(Mode::Shard), shard_(shard) {}

  [[nodiscard]] Mode mode() const noexcept { return mode_; }
  [[nodiscard]] ShardSpec shard() const noexcept { return shard_; }
  /// Reserves `count` consecutive run numbers; returns the first.
  std::size_t reserve(std::size_t count) noexcept {
    const std::size_t first = next_;
    next_ += count;
    return first;
  }
  /// True when this process computes run number `run`.
  [[nodiscard]] bool computes(std::size_t run) const noexcept {
    return mode_ == Mode::All || (mode_ == Mode::Shard && (run + run / shard_.n) % shard_.n == shard_.k - 1);
  }
  /// Keeps run i of part `name` (a shard, for its file).
  void put(const std::string& name, std::size_t i, std::string record);
  /// The record of run i of part `name` (a merge); nullptr, and an error, when absent.
  [[nodiscard]] const std::string* get(const std::string& name, std::size_t i);
  /// Records an error (a merge goes on, then main exits 2 naming the first errors).
  void fail(std::string why);
  [[nodiscard]] const std::vector<std::string>& errors() const noexcept { return errors_; }
  [[nodiscard]] std::size_t records() const noexcept { return records_.size(); }

  /// Writes the partial file: header, one line per record, an end line with the count and
  /// a checksum. Empty on success, else why not.
  [[nodiscard]] std::string write(const std::string& path, const PartialHeader& h) const;
  /// Reads the partial files of a merge into a Merge ledger: every file well formed, all of
  /// one campaign, seed, option set and build, each shard once, none missing. Empty on
  /// success, else the message (naming the file and the field, or the missing shards).
  [[nodiscard]] static std::string read(const std::vector<std::string>& paths, RunLedger& out, PartialHeader& h);
  /// Parses one partial file's text (for read() and the tests). Empty on success.
  [[nodiscard]] static std::string parse(const std::string& text, PartialHeader& h,
                                         std::map<std::pair<std::string, std::size_t>, std::string>& records);

 private:
  Mode mode_ = Mode::All;
  ShardSpec shard_;
  std::size_t next_ = 0;
  std::map<std::pair<std::string, std::size_t>, std::string> records_;
  std::vector<std::string> errors_;
};

/// Record text of the run types (exact round trip); read_record() fails naming the field.
void write_record(RecordWriter& w, const Outcome& o);
bool read_record(RecordReader& r, Outcome& o);
void write_record(RecordWriter& w, const std::vector<TrackingEpoch>& flight);
bool read_record(RecordReader& r, std::vector<TrackingEpoch>& flight);

}  // namespace boundloc::sim
