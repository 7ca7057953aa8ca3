// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/shard.hpp"

#include <cerrno>
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "boundloc/capacities.hpp"
#include "boundloc/version.hpp"

#ifndef BOUNDLOC_SIM_GIT_DESCRIBE
#define BOUNDLOC_SIM_GIT_DESCRIBE "unknown"
#endif

namespace boundloc::sim {

namespace {

constexpr const char* kMagic = "boundloc-sim-partial 1";
constexpr std::size_t kMaxShards = 100000;
constexpr std::size_t kMaxBoxesPerRobot = 1u << 20;
constexpr std::size_t kMaxEpochs = 1u << 24;

std::uint64_t fnv1a(std::string_view s, std::uint64_t h = 1469598103934665603ULL) {
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string hex16(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016" PRIx64, v);
  return b;
}

bool parse_size(std::string_view t, std::size_t& v) {
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

}  // namespace

std::string parse_shard(const std::string& text, ShardSpec& out) {
  const auto slash = text.find('/');
  ShardSpec s;
  if (slash == std::string::npos || !parse_size(std::string_view(text).substr(0, slash), s.k) ||
      !parse_size(std::string_view(text).substr(slash + 1), s.n))
    return "'" + text + "' is not K/N (e.g. 2/4)";
  if (s.n < 1 || s.n > kMaxShards) return "'" + text + "': N must be 1 to " + std::to_string(kMaxShards);
  if (s.k < 1 || s.k > s.n) return "'" + text + "': K must be 1 to N";
  out = s;
  return {};
}

void RecordWriter::u(std::uint64_t v) {
  if (!s_.empty()) s_ += ' ';
  s_ += std::to_string(v);
}

void RecordWriter::i(std::int64_t v) {
  if (!s_.empty()) s_ += ' ';
  s_ += std::to_string(v);
}

void RecordWriter::d(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%a", v);  // exact; inf, -inf and nan read back by strtod
  if (!s_.empty()) s_ += ' ';
  s_ += b;
}

bool RecordReader::token(const char* field, std::string_view& t) {
  if (!err_.empty()) return false;
  while (pos_ < s_.size() && s_[pos_] == ' ') ++pos_;
  const std::size_t start = pos_;
  while (pos_ < s_.size() && s_[pos_] != ' ') ++pos_;
  t = s_.substr(start, pos_ - start);
  if (t.empty()) err_ = std::string("field '") + field + "' missing (record cut short)";
  return err_.empty();
}

bool RecordReader::u(const char* field, std::uint64_t& v, std::uint64_t max) {
  std::string_view t;
  if (!token(field, t)) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || v > max)
    err_ = std::string("field '") + field + "': '" + std::string(t.substr(0, 40)) + "' is not an integer 0 to " +
           std::to_string(max);
  return err_.empty();
}

bool RecordReader::i(const char* field, std::int64_t& v) {
  std::string_view t;
  if (!token(field, t)) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size())
    err_ = std::string("field '") + field + "': '" + std::string(t.substr(0, 40)) + "' is not an integer";
  return err_.empty();
}

bool RecordReader::b(const char* field, bool& v) {
  std::uint64_t x = 0;
  if (!u(field, x, 1)) return false;
  v = x == 1;
  return true;
}

bool RecordReader::d(const char* field, double& v) {
  std::string_view t;
  if (!token(field, t)) return false;
  const std::string s(t);
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || s.size() > 40)
    err_ = std::string("field '") + field + "': '" + s.substr(0, 40) + "' is not a number";
  return err_.empty();
}

bool RecordReader::iv(const char* field, Interval& v) {
  double lo = 0, hi = 0;
  if (!d(field, lo) || !d(field, hi)) return false;
  v = Interval(lo, hi);  // [+inf, -inf] and NaN read back as the empty interval
  return true;
}

bool RecordReader::count(const char* field, std::size_t& v, std::size_t max) {
  std::uint64_t x = 0;
  if (!u(field, x, max)) return false;
  v = static_cast<std::size_t>(x);
  return true;
}

bool RecordReader::done() {
  if (!err_.empty()) return false;
  while (pos_ < s_.size() && s_[pos_] == ' ') ++pos_;
  if (pos_ != s_.size()) err_ = "unexpected text after the last field";
  return err_.empty();
}

std::string result_options(const CampaignOptions& opt) {
  char b[256];
  std::snprintf(
      b, sizeof b,
      "positions=%zu epochs=%zu flights=%zu mode=%s epsilon_m=%a epsilon_yaw_rad=%a epsilon_rel=%a wallclock=%d",
      opt.n_positions, opt.trajectory_epochs, opt.flights, opt.mode == SearchMode::Joint ? "joint" : "decoupled",
      opt.epsilon_m, opt.epsilon_yaw_rad, opt.epsilon_rel, opt.wallclock ? 1 : 0);
  return b;
}

std::string parse_result_options(const std::string& text, CampaignOptions& opt) {
  std::istringstream in(text);
  std::string kv;
  std::set<std::string> seen;
  CampaignOptions o = opt;
  while (in >> kv) {
    const auto eq = kv.find('=');
    const std::string key = kv.substr(0, eq == std::string::npos ? kv.size() : eq);
    const std::string val = eq == std::string::npos ? std::string() : kv.substr(eq + 1);
    RecordReader r(val);
    bool ok = false;
    if (key == "positions") ok = r.count("positions", o.n_positions, 50);
    else if (key == "epochs") ok = r.count("epochs", o.trajectory_epochs, 100000);
    else if (key == "flights") ok = r.count("flights", o.flights, 100000000);
    else if (key == "epsilon_m") ok = r.d("epsilon_m", o.epsilon_m);
    else if (key == "epsilon_yaw_rad") ok = r.d("epsilon_yaw_rad", o.epsilon_yaw_rad);
    else if (key == "epsilon_rel") ok = r.d("epsilon_rel", o.epsilon_rel);
    else if (key == "wallclock") ok = r.b("wallclock", o.wallclock);
    else if (key == "mode") {
      if (val != "joint" && val != "decoupled") return "mode '" + val + "' is not joint or decoupled";
      o.mode = val == "joint" ? SearchMode::Joint : SearchMode::Decoupled;
      seen.insert(key);
      continue;
    } else return "unknown option '" + key + "'";
    if (!ok || !r.done()) return r.error();
    seen.insert(key);
  }
  for (const char* k :
       {"positions", "epochs", "flights", "mode", "epsilon_m", "epsilon_yaw_rad", "epsilon_rel", "wallclock"})
    if (seen.count(k) == 0) return std::string("'") + k + "' missing";
  opt = o;
  return {};
}

std::string build_version() {
  return std::string("boundloc ") + BOUNDLOC_VERSION_STRING + " (" + BOUNDLOC_SIM_GIT_DESCRIBE + ")";
}

std::string build_id() {
  std::ifstream f("/proc/self/exe", std::ios::binary);
  if (!f) return "unknown";
  std::uint64_t h = 1469598103934665603ULL;
  char buf[1 << 16];
  while (f.read(buf, sizeof buf) || f.gcount() > 0)
    h = fnv1a(std::string_view(buf, static_cast<std::size_t>(f.gcount())), h);
  return hex16(h);
}

void RunLedger::put(const std::string& name, std::size_t i, std::string record) {
  records_[{name, i}] = std::move(record);
}

const std::string* RunLedger::get(const std::string& name, std::size_t i) {
  const auto it = records_.find({name, i});
  if (it != records_.end()) return &it->second;
  fail("run " + name + " " + std::to_string(i) + " is in no partial file (a partial of another campaign?)");
  return nullptr;
}

void RunLedger::fail(std::string why) {
  if (errors_.size() < 20) errors_.push_back(std::move(why));
}

std::string RunLedger::write(const std::string& path, const PartialHeader& h) const {
  std::string s = std::string(kMagic) + "\ncampaign " + h.campaign + "\nseed " + std::to_string(h.seed) + "\noptions " +
                  h.options + "\nversion " + h.version + "\nbuild " + h.build + "\nshard " + std::to_string(h.shard.k) +
                  "/" + std::to_string(h.shard.n) + "\n";
  for (const auto& [key, rec] : records_) s += "run " + key.first + " " + std::to_string(key.second) + " " + rec + "\n";
  s += "end " + std::to_string(records_.size()) + " " + hex16(fnv1a(s)) + "\n";
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return path + ": cannot create (" + std::strerror(errno) + ")";
  const bool ok = std::fwrite(s.data(), 1, s.size(), f) == s.size();
  if (std::fclose(f) != 0 || !ok) return path + ": cannot write";
  // Whole or absent: a task killed while writing leaves no partial file behind.
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return path + ": cannot rename from " + tmp;
  return {};
}

std::string RunLedger::parse(const std::string& text, PartialHeader& h,
                             std::map<std::pair<std::string, std::size_t>, std::string>& records) {
  std::size_t pos = 0, line_no = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) return false;  // every line ends in '\n', the last one too
    line = std::string_view(text).substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    return true;
  };
  std::string_view line;
  if (!next_line(line) || line != kMagic) {
    if (line.starts_with("boundloc-sim-partial "))
      return "format '" + std::string(line.substr(0, 60)) + "' is not supported (this tool reads '" + kMagic + "')";
    return "not a boundloc-sim partial result (first line is not '" + std::string(kMagic) + "')";
  }
  auto field = [&](const char* key, std::string& value) -> std::string {
    if (!next_line(line)) return std::string("field '") + key + "' missing (file cut short)";
    const std::string prefix = std::string(key) + " ";
    if (!line.starts_with(prefix))
      return "line " + std::to_string(line_no) + ": expected field '" + key + "', found '" +
             std::string(line.substr(0, 40)) + "'";
    value = std::string(line.substr(prefix.size()));
    if (value.empty()) return std::string("field '") + key + "' is empty";
    return {};
  };
  std::string seed, shard;
  for (auto [key, dst] : {std::pair<const char*, std::string*>{"campaign", &h.campaign},
                          {"seed", &seed},
                          {"options", &h.options},
                          {"version", &h.version},
                          {"build", &h.build},
                          {"shard", &shard}})
    if (std::string e = field(key, *dst); !e.empty()) return e;
  {
    RecordReader r(seed);
    if (!r.u("seed", h.seed) || !r.done()) return r.error();
  }
  if (std::string e = parse_shard(shard, h.shard); !e.empty()) return "field 'shard': " + e;
  CampaignOptions probe;
  if (std::string e = parse_result_options(h.options, probe); !e.empty()) return "field 'options': " + e;
  std::size_t n = 0;
  for (;;) {
    const std::size_t line_start = pos;
    if (!next_line(line)) return "field 'end' missing (file cut short at line " + std::to_string(line_no + 1) + ")";
    if (line.starts_with("end ")) {
      const std::string expect = std::to_string(n) + " " + hex16(fnv1a(std::string_view(text).substr(0, line_start)));
      if (line.substr(4) != expect) {
        if (!line.substr(4).starts_with(std::to_string(n) + " "))
          return "field 'end': the file says " + std::string(line.substr(4, 20)) + " records, it holds " +
                 std::to_string(n);
        return "field 'end': checksum mismatch (the file was changed or damaged)";
      }
      if (pos != text.size()) return "line " + std::to_string(line_no + 1) + ": text after the end line";
      return {};
    }
    if (!line.starts_with("run "))
      return "line " + std::to_string(line_no) + ": expected field 'run' or 'end', found '" +
             std::string(line.substr(0, 40)) + "'";
    const std::string_view rest = line.substr(4);
    const std::size_t sp1 = rest.find(' ');
    const std::size_t sp2 = sp1 == std::string_view::npos ? sp1 : rest.find(' ', sp1 + 1);
    std::size_t idx = 0;
    if (sp1 == 0 || sp2 == std::string_view::npos || !parse_size(rest.substr(sp1 + 1, sp2 - sp1 - 1), idx))
      return "line " + std::to_string(line_no) + ": field 'run' is not 'run NAME INDEX RECORD'";
    auto key = std::make_pair(std::string(rest.substr(0, sp1)), idx);
    if (records.count(key) != 0)
      return "line " + std::to_string(line_no) + ": field 'run': " + key.first + " " + std::to_string(idx) + " twice";
    records.emplace(std::move(key), std::string(rest.substr(sp2 + 1)));
    ++n;
  }
}

std::string RunLedger::read(const std::vector<std::string>& paths, RunLedger& out, PartialHeader& h) {
  if (paths.empty()) return "no partial files given";
  out = RunLedger();
  out.mode_ = Mode::Merge;
  std::map<std::size_t, std::string> by_shard;  // k -> file
  std::string first;
  for (const std::string& path : paths) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return path + ": cannot open";
    std::stringstream ss;
    ss << f.rdbuf();
    PartialHeader ph;
    std::map<std::pair<std::string, std::size_t>, std::string> recs;
    if (std::string e = parse(ss.str(), ph, recs); !e.empty()) return path + ": " + e;
    if (first.empty()) {
      h = ph;
      first = path;
    } else {
      auto differ = [&](const char* what, const std::string& a, const std::string& b) {
        return path + ": " + what + " '" + b + "', but " + first + " has '" + a + "': partials of another " + what +
               " cannot be merged";
      };
      if (ph.campaign != h.campaign) return differ("campaign", h.campaign, ph.campaign);
      if (ph.seed != h.seed) return differ("seed", std::to_string(h.seed), std::to_string(ph.seed));
      if (ph.options != h.options) return differ("options", h.options, ph.options);
      if (ph.version != h.version) return differ("version", h.version, ph.version);
      if (ph.build != h.build) return differ("build", h.build, ph.build);
      if (ph.shard.n != h.shard.n) return differ("shard count", std::to_string(h.shard.n), std::to_string(ph.shard.n));
    }
    if (const auto it = by_shard.find(ph.shard.k); it != by_shard.end())
      return path + ": shard " + std::to_string(ph.shard.k) + "/" + std::to_string(ph.shard.n) + " already read from " +
             it->second;
    by_shard[ph.shard.k] = path;
    for (auto& [key, rec] : recs) {
      if (out.records_.count(key) != 0)
        return path + ": run " + key.first + " " + std::to_string(key.second) + " is in two shards";
      out.records_.emplace(key, std::move(rec));
    }
  }
  std::string missing;
  std::size_t n_missing = 0;
  for (std::size_t k = 1; k <= h.shard.n; ++k)
    if (by_shard.count(k) == 0) {
      if (++n_missing <= 20) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
    }
  if (n_missing != 0)
    return "missing shard" + std::string(n_missing > 1 ? "s " : " ") + missing + (n_missing > 20 ? ", ..." : "") +
           " of " + std::to_string(h.shard.n) + " (campaign " + h.campaign + "): run them with --shard K/" +
           std::to_string(h.shard.n) + ", then merge again";
  h.shard = ShardSpec{};
  return {};
}

namespace {

void write_pose(RecordWriter& w, const Pose& p) {
  for (double v : p) w.d(v);
}

bool read_pose(RecordReader& r, const char* field, Pose& p) {
  for (double& v : p)
    if (!r.d(field, v)) return false;
  return true;
}

}  // namespace

void write_record(RecordWriter& w, const Outcome& o) {
  w.u(static_cast<std::uint64_t>(o.status));
  w.u(o.solve_us);
  w.u(o.boxes_processed);
  w.i(o.bound_violations);
  w.u(o.robots.size());
  for (const RobotOutcome& r : o.robots) {
    for (std::size_t k = 0; k < 6; ++k) w.iv(r.hull[k]);
    w.u(r.n_boxes);
    w.i(r.components);
    w.b(r.contained);
    for (const Pose* p : {&r.truth, &r.center, &r.interval_lm, &r.lm_truth, &r.lm_centre, &r.lm_centre_yaw0})
      write_pose(w, *p);
    w.u(r.boxes.size());
    for (const XyYawBox& b : r.boxes)
      for (std::size_t k = 0; k < 3; ++k) w.iv(b[k]);
  }
}

bool read_record(RecordReader& r, Outcome& o) {
  o = Outcome{};
  std::uint64_t status = 0;
  std::int64_t bv = 0;
  std::size_t n_robots = 0;
  if (!r.u("status", status, static_cast<std::uint64_t>(SolveStatus::InvalidProblem)) || !r.u("solve_us", o.solve_us) ||
      !r.u("boxes_processed", o.boxes_processed) || !r.i("bound_violations", bv) ||
      !r.count("robots", n_robots, kMaxRobots))
    return false;
  o.status = static_cast<SolveStatus>(status);
  o.bound_violations = static_cast<int>(std::clamp<std::int64_t>(bv, -1, 1 << 20));
  o.robots.resize(n_robots);
  for (RobotOutcome& ro : o.robots) {
    std::int64_t comp = 0;
    std::size_t n_boxes = 0;
    for (std::size_t k = 0; k < 6; ++k)
      if (!r.iv("hull", ro.hull[k])) return false;
    if (!r.count("n_boxes", ro.n_boxes, kMaxBoxesPerRobot) || !r.i("components", comp) ||
        !r.b("contained", ro.contained) || !read_pose(r, "truth", ro.truth) || !read_pose(r, "center", ro.center) ||
        !read_pose(r, "interval_lm", ro.interval_lm) || !read_pose(r, "lm_truth", ro.lm_truth) ||
        !read_pose(r, "lm_centre", ro.lm_centre) || !read_pose(r, "lm_centre_yaw0", ro.lm_centre_yaw0) ||
        !r.count("boxes", n_boxes, kMaxBoxesPerRobot))
      return false;
    ro.components = static_cast<int>(std::clamp<std::int64_t>(comp, 0, 1 << 20));
    ro.boxes.resize(n_boxes);
    for (XyYawBox& b : ro.boxes)
      for (std::size_t k = 0; k < 3; ++k)
        if (!r.iv("box", b[k])) return false;
  }
  return true;
}

void write_record(RecordWriter& w, const std::vector<TrackingEpoch>& flight) {
  w.u(flight.size());
  for (const TrackingEpoch& e : flight) {
    w.d(e.t_s);
    w.b(e.bounds_hold);
    w.b(e.premise_alone);
    w.b(e.premise_tracked);
    w.u(static_cast<std::uint64_t>(e.path));
    w.b(e.camera_lost[0]);
    w.b(e.camera_lost[1]);
    w.u(e.landmarks[0]);
    w.u(e.landmarks[1]);
    for (const auto* side : {&e.alone, &e.tracked})
      for (const TrackedRobot& t : *side) {
        w.b(t.nonempty);
        w.b(t.contained);
        w.u(t.n_boxes);
        w.d(t.wx);
        w.d(t.wy);
        w.d(t.wyaw);
      }
    w.d(e.alone_ms);
    w.d(e.tracked_ms);
    w.u(e.alone_boxes);
    w.u(e.tracked_boxes);
  }
}

bool read_record(RecordReader& r, std::vector<TrackingEpoch>& flight) {
  std::size_t n = 0;
  if (!r.count("epochs", n, kMaxEpochs)) return false;
  flight.assign(n, TrackingEpoch{});
  for (TrackingEpoch& e : flight) {
    std::uint64_t path = 0;
    if (!r.d("t_s", e.t_s) || !r.b("bounds_hold", e.bounds_hold) || !r.b("premise_alone", e.premise_alone) ||
        !r.b("premise_tracked", e.premise_tracked) ||
        !r.u("path", path, static_cast<std::uint64_t>(TrackPath::InvalidProblem)) ||
        !r.b("camera_lost", e.camera_lost[0]) || !r.b("camera_lost", e.camera_lost[1]) ||
        !r.count("landmarks", e.landmarks[0], kMaxObservationsPerRobot) ||
        !r.count("landmarks", e.landmarks[1], kMaxObservationsPerRobot))
      return false;
    e.path = static_cast<TrackPath>(path);
    for (auto* side : {&e.alone, &e.tracked})
      for (TrackedRobot& t : *side)
        if (!r.b("nonempty", t.nonempty) || !r.b("contained", t.contained) ||
            !r.count("n_boxes", t.n_boxes, kMaxBoxesPerRobot) || !r.d("wx", t.wx) || !r.d("wy", t.wy) ||
            !r.d("wyaw", t.wyaw))
          return false;
    if (!r.d("alone_ms", e.alone_ms) || !r.d("tracked_ms", e.tracked_ms) || !r.u("alone_boxes", e.alone_boxes) ||
        !r.u("tracked_boxes", e.tracked_boxes))
      return false;
  }
  return true;
}

}  // namespace boundloc::sim
