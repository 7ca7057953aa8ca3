// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/study.hpp"

// GCC 12 reports a false -Wrestrict on inlined std::string concatenation at -O3
// (GCC bug 105329); this file only builds report text.
#pragma GCC diagnostic ignored "-Wrestrict"

#include <algorithm>
#include <numbers>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <thread>

#include "boundloc/report/stats.hpp"
#include "boundloc/report/svg.hpp"
#include "boundloc/report/parallel.hpp"
#include "boundloc/sim/tracking.hpp"
#include "boundloc/sim/validation.hpp"

namespace boundloc::sim {

namespace {
constexpr double kRad2Deg = 180.0 / std::numbers::pi;
using report::summarize;
using report::Summary;

struct Paper3 {
  double min, mean, max;
};
// Paper table I (single robot | two robots), table II; cm, cm, degrees.
constexpr Paper3 kT1Single[3] = {{3.62, 15.8, 53.8}, {2.0, 8.0, 16.53}, {0.75, 2.1, 5.6}};
constexpr Paper3 kT1Coop[3] = {{2.8, 15.4, 60}, {1.1, 8.1, 18.6}, {0.67, 2.1, 6.2}};
constexpr Paper3 kT2[3] = {{11.09, 32.5, 357.3}, {2.9, 14.45, 83.39}, {2.09, 5.62, 48}};
struct Paper6 {
  double h_mean, h_p95, h_max, y_mean, y_p95, y_max;
};
constexpr Paper6 kT3[4] = {{1.51, 3.52, 17.5, 0.16, 0.41, 1.99},
                           {1.43, 3.36, 10.1, 0.14, 0.36, 1.06},
                           {1.43, 3.36, 10.1, 0.14, 0.36, 1.06},
                           {351.7, 645.2, 721.9, 39.1, 105.7, 179.3}};
constexpr Paper6 kT4[4] = {{5.39, 13.61, 167.7, 0.80, 2.59, 19.4},
                           {4.11, 7.00, 328.4, 0.56, 1.19, 39.4},
                           {2.90, 6.68, 34.1, 0.36, 1.08, 5.79},
                           {391.9, 760.8, 1074, 140.5, 179.0, 180.0}};
constexpr Paper6 kT5[2] = {{3.03, 6.01, 7.22, 0.58, 1.63, 3.02}, {4.2, 9.47, 20.6, 0.26, 0.66, 5.25}};
constexpr int kNumMethods = 5;
const char* const kMethods[kNumMethods] = {"Interval (CoB)", "Interval + LM", "LM (from truth)",
                                           "LM (from room centre, compass heading)",
                                           "LM (from room centre, heading 0)"};

/// An outcome no table reads: a run of another shard, or a merge's unreadable record.
Outcome placeholder() {
  Outcome o;
  o.status = SolveStatus::InvalidProblem;
  return o;
}

bool solved(const Outcome& o) { return o.status != SolveStatus::InvalidProblem && o.status != SolveStatus::Infeasible; }

/// Widths (cm, cm, deg) of robot r over the outcomes (robot -1 = every robot).
std::array<std::vector<double>, 3> widths(const std::vector<Outcome>& out, int r) {
  std::array<std::vector<double>, 3> w;
  for (const Outcome& o : out) {
    if (!solved(o)) continue;
    for (std::size_t k = 0; k < o.robots.size(); ++k) {
      if (r >= 0 && static_cast<int>(k) != r) continue;
      const PoseBox& h = o.robots[k].hull;
      w[0].push_back(100 * h[pose::kX].diam());
      w[1].push_back(100 * h[pose::kY].diam());
      w[2].push_back(kRad2Deg * h[pose::kYaw].diam());
    }
  }
  return w;
}

const Pose& method_pose(const RobotOutcome& r, int m) {
  switch (m) {
    case 0: return r.center;
    case 1: return r.interval_lm;
    case 2: return r.lm_truth;
    case 3: return r.lm_centre;
    default: return r.lm_centre_yaw0;
  }
}

/// Horizontal (cm) and heading (deg) errors of method m for robot r (-1 = all robots).
std::array<std::vector<double>, 2> errors(const std::vector<Outcome>& out, int r, int m) {
  std::array<std::vector<double>, 2> e;
  for (const Outcome& o : out) {
    if (!solved(o)) continue;
    for (std::size_t k = 0; k < o.robots.size(); ++k) {
      if (r >= 0 && static_cast<int>(k) != r) continue;
      const RobotOutcome& ro = o.robots[k];
      e[0].push_back(100 * horizontal_error(method_pose(ro, m), ro.truth));
      e[1].push_back(kRad2Deg * heading_error(method_pose(ro, m), ro.truth));
    }
  }
  return e;
}

std::vector<std::vector<std::string>> width_rows(const std::array<std::vector<double>, 3>& w, const Paper3* paper,
                                                 bool p95) {
  const char* names[3] = {"x (cm)", "y (cm)", "yaw (deg)"};
  std::vector<std::vector<std::string>> rows;
  for (int c = 0; c < 3; ++c) {
    const Summary s = summarize(w[static_cast<std::size_t>(c)]);
    std::vector<std::string> row{names[c], vs(s.min, paper[c].min), vs(s.mean, paper[c].mean)};
    if (p95) row.push_back(fmt(s.p95));
    row.push_back(vs(s.max, paper[c].max));
    rows.push_back(row);
  }
  return rows;
}

std::vector<std::string> error_row(const std::string& name, const std::array<std::vector<double>, 2>& e,
                                   const Paper6* p) {
  const Summary h = summarize(e[0]), y = summarize(e[1]);
  return {name,
          vs(h.mean, p ? p->h_mean : -1),
          vs(h.p95, p ? p->h_p95 : -1),
          vs(h.max, p ? p->h_max : -1),
          vs(y.mean, p ? p->y_mean : -1),
          vs(y.p95, p ? p->y_p95 : -1),
          vs(y.max, p ? p->y_max : -1)};
}

const std::vector<std::string> kErrHeader{"method",           "horiz. mean (cm)",   "horiz. 95 % (cm)",
                                          "horiz. max (cm)",  "heading mean (deg)", "heading 95 % (deg)",
                                          "heading max (deg)"};

report::SvgPanel room_panel(const Room& room, const std::string& title) {
  report::SvgPanel p(room.x_min - 0.3, room.x_max + 0.3, room.y_min - 0.5, room.y_max + 0.3, title, "x (m)", "y (m)",
                     true);
  p.rect(room.x_min, room.x_max, room.y_min, room.y_max, "none", "#888", 0.0);
  for (std::size_t i = 0; i < room.landmarks.size(); ++i) {
    const auto& l = room.landmarks[i];
    p.marker(l[0], l[1], "s", "#2a2", 4);
    p.text(l[0], l[1] - 0.28, "L" + std::to_string(i + 1), "#171", 10, "middle");
  }
  p.marker(room.base[0], room.base[1], "+", "#000", 6);
  p.text(room.base[0] + 0.15, room.base[1] + 0.1, "base", "#000", 10);
  p.compact_ticks(true);
  p.tick_steps(1.0, 1.0);
  p.legend_below(true);  // never over the data
  return p;
}

/// Legend entries of the room's fixed elements (after the data's own entries).
void room_legend(report::SvgPanel& p) {
  p.legend("landmark (known position)", "#2a2", "s");
  p.legend("base station", "#000", "+");
}

void draw_boxes(report::SvgPanel& p, const RobotOutcome& r, const std::string& color) {
  for (const auto& b : r.boxes) p.rect(b[0].lb(), b[0].ub(), b[1].lb(), b[1].ub(), color, color, 0.55);
}

/// The used position nearest to (x, y).
int nearest_used(const std::vector<int>& used, double x, double y) {
  const auto pos = test_positions();
  int best = 0;
  double bd = 1e300;
  for (std::size_t i = 0; i < used.size(); ++i) {
    const auto& q = pos[static_cast<std::size_t>(used[i])];
    const double d = std::hypot(q[0] - x, q[1] - y);
    if (d < bd) {
      bd = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::vector<int> fig5_r1(const std::vector<int>& used) {
  std::vector<int> v;
  for (auto [x, y] : std::vector<std::pair<double, double>>{{-3.0, 1.0}, {0.0, 1.0}, {-1.5, 3.5}, {3.0, 5.5}}) {
    const int k = nearest_used(used, x, y);
    if (std::find(v.begin(), v.end(), k) == v.end()) v.push_back(k);
  }
  return v;
}

/// The CPU's model name from /proc/cpuinfo ("unknown CPU" elsewhere).
std::string cpu_model() {
  std::FILE* f = std::fopen("/proc/cpuinfo", "r");
  if (!f) return "unknown CPU";
  char line[512];
  std::string name = "unknown CPU";
  while (std::fgets(line, sizeof line, f)) {
    if (std::strncmp(line, "model name", 10) == 0) {
      const char* c = std::strchr(line, ':');
      if (c) {
        name = c + 1;
        while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.erase(name.begin());
        while (!name.empty() && (name.back() == '\n' || name.back() == ' ')) name.pop_back();
      }
      break;
    }
  }
  std::fclose(f);
  const unsigned n = std::thread::hardware_concurrency();
  return name + ", " + std::to_string(n) + " cores";
}

}  // namespace

Study::Study(CampaignOptions opt, std::string fig_dir, std::FILE* out)
    : opt_(opt), fig_dir_(std::move(fig_dir)), out_(out) {
  std::error_code ec;
  std::filesystem::create_directories(fig_dir_, ec);
}

template <class T, class F>
void Study::runs(const std::string& name, std::vector<T>& out, F compute, bool parallel) {
  const std::size_t first = ledger_->reserve(out.size());
  if (ledger_->mode() == RunLedger::Mode::Merge) {
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::string* rec = ledger_->get(name, i);
      if (rec == nullptr) continue;
      RecordReader r(*rec);
      if (!read_record(r, out[i]) || !r.done()) {
        ledger_->fail("run " + name + " " + std::to_string(i) + ": " + r.error());
        out[i] = T{};
      }
    }
    return;
  }
  report::parallel_for(
      out.size(),
      [&](std::size_t i) {
        if (ledger_->computes(first + i)) compute(i, out[i]);
      },
      parallel ? opt_.threads : 1u, opt_.progress ? name : std::string());
  if (!shard_only()) return;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!ledger_->computes(first + i)) continue;
    RecordWriter w;
    write_record(w, out[i]);
    ledger_->put(name, i, w.str());
  }
}

std::string Study::wall(double v, int digits) const { return opt_.wallclock ? fmt(v, digits) : "-"; }

/// A merged outcome with another robot count than its configuration is refused (never indexed).
static void check_robots(RunLedger& ledger, const std::string& name, std::vector<Outcome>& out,
                         const std::vector<std::size_t>& robots) {
  if (ledger.mode() != RunLedger::Mode::Merge) return;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i].status == SolveStatus::Running ||
        (out[i].status != SolveStatus::InvalidProblem && out[i].robots.size() != robots[i])) {
      ledger.fail("run " + name + " " + std::to_string(i) + ": field 'robots' is " +
                  std::to_string(out[i].robots.size()) + ", the configuration has " + std::to_string(robots[i]));
      out[i] = placeholder();
    }
}

std::string Study::fig(const std::string& file) const { return (std::filesystem::path(fig_dir_) / file).string(); }

const std::vector<Outcome>* Study::outcomes(const std::string& name) const {
  auto it = results_.find(name);
  return it == results_.end() ? nullptr : &it->second;
}

const std::vector<Outcome>& Study::run(const std::string& name, CampaignKind kind, double eps_m, bool estimates,
                                       const std::vector<bool>& keep, std::vector<Config>* configs_out,
                                       SearchMode mode) {
  auto it = results_.find(name);
  if (it != results_.end()) {
    if (configs_out) *configs_out = configs_by_[name];
    return it->second;
  }
  CampaignOptions o = opt_;
  o.epsilon_m = eps_m;
  o.epsilon_yaw_rad = eps_m;  // the paper's rule: epsilon read as radians for yaw
  if (mode == SearchMode::Joint) o.mode = SearchMode::Joint;
  std::vector<Config> configs = make_configs(kind, o);
  std::vector<bool> k = keep;
  if (k.empty() && kind != CampaignKind::Single) k.assign(configs.size(), false);
  if (kind == CampaignKind::Single) k.assign(configs.size(), true);
  auto& res = results_[name];
  res.assign(configs.size(), placeholder());
  runs(name, res, [&](std::size_t i, Outcome& r) { r = run_config(configs[i], i < k.size() && k[i], estimates); });
  std::vector<std::size_t> robots;
  for (const Config& c : configs) robots.push_back(c.scenario.robots.size());
  check_robots(*ledger_, name, res, robots);
  configs_by_[name] = configs;
  if (!shard_only()) check(name, res);
  if (configs_out) *configs_out = configs;
  return res;
}

void Study::check(const std::string& name, const std::vector<Outcome>& out) {
  std::size_t bad = 0, invalid = 0, empty = 0, bounds = 0;
  for (const Outcome& o : out) {
    if (o.status == SolveStatus::InvalidProblem) ++invalid;
    if (o.status == SolveStatus::Infeasible) ++empty;
    if (o.bound_violations) ++bounds;
    if (o.guarantee_violated()) ++bad;
  }
  violations_ += bad;
  configs_ += out.size();
  char line[256];
  std::snprintf(line, sizeof line,
                "%s: %zu configurations, %zu with a violated bound, %zu invalid, %zu empty, guarantee violations: %zu",
                name.c_str(), out.size(), bounds, invalid, empty, bad);
  checks_.push_back(line);
  std::fprintf(out_, "%s\n", line);
}

void Study::emit_table(const std::string& t) {
  body_.paragraph(t.substr(1));
  std::fprintf(out_, "%s", t.c_str());
}

void Study::section(const std::string& title) {
  body_.heading(2, title);
  std::fprintf(out_, "\n## %s\n", title.c_str());
}

void Study::single() {
  const auto& out = run("single", CampaignKind::Single, opt_.epsilon_m, false, {});
  if (shard_only()) return;
  section("Campaign 1: single robot, three landmarks (table I, left)");
  Markdown t;
  t.table({"width", "min", "mean", "95 %", "max"}, width_rows(widths(out, 0), kT1Single, true));
  body_.paragraph("Width of the hull of the pose domain, ours (paper), over the " + std::to_string(out.size()) +
                  " positions.");
  emit_table(t.str());
  const Room room = paper_room();
  report::SvgFigure f(1, 1, 620, 640);
  f.title("Fig. 3: single robot, three landmarks, " + std::to_string(out.size()) + " test positions",
          "Top view of the pose domain's subpaving (x, y) at each position, one solve each; epsilon " +
              fmt(1000 * opt_.epsilon_m, 0) + " mm");
  auto& p = f.add(room_panel(room, ""));
  for (const Outcome& o : out)
    if (!o.robots.empty()) draw_boxes(p, o.robots[0], "#1f5fbf");
  p.legend("subpaving (x, y)", "#1f5fbf", "rect");
  room_legend(p);
  (void)f.write(fig("fig3_single.svg"));
  body_.image("figure 3", "fig3_single.svg");
}

void Study::coop() {
  const std::vector<int> used = used_positions(opt_.n_positions);
  const int r1 = nearest_used(used, -3.0, 3.0);
  const std::vector<Config> configs = make_configs(CampaignKind::Coop, opt_);
  std::vector<bool> keep(configs.size());
  for (std::size_t i = 0; i < configs.size(); ++i) keep[i] = configs[i].pos[0] == r1;
  std::vector<Config> cf;
  const auto& out = run("coop", CampaignKind::Coop, opt_.epsilon_m, true, keep, &cf);
  if (shard_only()) return;
  section("Campaign 2: two robots, full visibility (table I, right)");
  Markdown t;
  t.table({"width", "min", "mean", "95 %", "max"}, width_rows(widths(out, -1), kT1Coop, true));
  body_.paragraph("Width of the hull of each robot's pose domain, ours (paper), over both robots of the " +
                  std::to_string(out.size()) + " ordered pairs.");
  emit_table(t.str());
  // Gain per robot w.r.t. the single-robot case at the same position.
  if (const auto* single = outcomes("single")) {
    std::size_t smaller = 0, larger = 0, n = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!solved(out[i])) continue;
      for (int k = 0; k < 2; ++k) {
        const auto& s = (*single)[static_cast<std::size_t>(cf[i].pos[static_cast<std::size_t>(k)])];
        if (!solved(s)) continue;
        const double a = out[i].robots[static_cast<std::size_t>(k)].hull[pose::kX].diam();
        const double b = s.robots[0].hull[pose::kX].diam();
        ++n;
        if (a < 0.95 * b) ++smaller;
        if (a > 1.05 * b) ++larger;
      }
    }
    body_.paragraph(
        "Compared with the single-robot domain at the same position, the x width is more than 5 % "
        "smaller in " +
        std::to_string(smaller) + " of " + std::to_string(n) + " robot-configurations and more than 5 % larger in " +
        std::to_string(larger) +
        " (each campaign draws its own measurement errors, so this mixes the gain of cooperation with "
        "the spread of the errors, plus the epsilon effect the paper notes).");
  }
  const Room room = paper_room();
  report::SvgFigure f(1, 1, 620, 640);
  const auto r1p = test_positions()[static_cast<std::size_t>(used[static_cast<std::size_t>(r1)])];
  f.title("Fig. 4: two robots, full visibility",
          "R1 fixed at (" + fmt(r1p[0], 1) + ", " + fmt(r1p[1], 1) +
              ") m (blue, circled); R2 at each other position (red), one solve per pair");
  auto& p = f.add(room_panel(room, ""));
  bool r1_drawn = false;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!keep[i] || out[i].robots.size() < 2) continue;
    draw_boxes(p, out[i].robots[1], "#d62728");
    if (!r1_drawn) {
      draw_boxes(p, out[i].robots[0], "#1f5fbf");
      p.marker(out[i].robots[0].truth[0], out[i].robots[0].truth[1], "o", "#1f5fbf", 14);
      r1_drawn = true;
    }
  }
  p.legend("R1 subpaving (x, y)", "#1f5fbf", "rect");
  p.legend("R1 true position", "#1f5fbf", "o");
  p.legend("R2 subpavings", "#d62728", "rect");
  room_legend(p);
  (void)f.write(fig("fig4_coop.svg"));
  body_.image("figure 4", "fig4_coop.svg");
}

void Study::reduced() {
  const std::vector<int> used = used_positions(opt_.n_positions);
  const std::vector<int> r1s = fig5_r1(used);
  const std::vector<Config> configs = make_configs(CampaignKind::Reduced, opt_);
  std::vector<bool> keep(configs.size());
  for (std::size_t i = 0; i < configs.size(); ++i)
    keep[i] = std::find(r1s.begin(), r1s.end(), configs[i].pos[0]) != r1s.end();
  std::vector<Config> cf;
  const auto& out = run("reduced", CampaignKind::Reduced, opt_.epsilon_m, true, keep, &cf);
  if (shard_only()) return;
  section("Campaign 3: two robots, robot 2 sees one landmark (table II)");
  Markdown t;
  t.table({"width of R2", "min", "mean", "95 %", "max"}, width_rows(widths(out, 1), kT2, true));
  std::size_t two_part = 0, n = 0;
  std::vector<std::string> examples;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!solved(out[i])) continue;
    ++n;
    if (out[i].robots[1].components >= 2) {
      ++two_part;
      if (examples.size() < 6) {
        const auto pos = test_positions();
        const auto& a = pos[static_cast<std::size_t>(used[static_cast<std::size_t>(cf[i].pos[0])])];
        const auto& b = pos[static_cast<std::size_t>(used[static_cast<std::size_t>(cf[i].pos[1])])];
        examples.push_back("R1 (" + fmt(a[0], 1) + ", " + fmt(a[1], 1) + ") R2 (" + fmt(b[0], 1) + ", " + fmt(b[1], 1) +
                           ")");
      }
    }
  }
  body_.paragraph("Width of the hull of R2's pose domain, ours (paper), over the " + std::to_string(out.size()) +
                  " ordered pairs; R1 sees the three landmarks, R2 only landmark 2 (the middle one).");
  body_.paragraph(t.str().substr(1));
  std::string ex;
  for (const auto& e : examples) ex += (ex.empty() ? "" : "; ") + e;
  body_.paragraph("Two-part domains (R2's subpaving has two or more disconnected parts in the top view): " +
                  std::to_string(two_part) + " of " + std::to_string(n) + " configurations" +
                  (ex.empty() ? "." : " (e.g. " + ex + ")."));
  std::fprintf(out_, "%sTwo-part domains of R2: %zu of %zu\n", t.str().c_str(), two_part, n);
  const Room room = paper_room();
  report::SvgFigure f(2, 2, 520, 560);
  f.title("Fig. 5: two robots, R2 sees one landmark (L2, the middle one)",
          "R1 (blue, circled) sees the three landmarks; R2's subpaving (red) at each other test position; "
          "one panel per position of R1");
  for (int r1 : r1s) {
    const auto pos = test_positions()[static_cast<std::size_t>(used[static_cast<std::size_t>(r1)])];
    auto& p = f.add(room_panel(room, "R1 at (" + fmt(pos[0], 1) + ", " + fmt(pos[1], 1) + ") m"));
    p.legend("R1 subpaving", "#1f5fbf", "rect");
    p.legend("R1 true position", "#1f5fbf", "o");
    p.legend("R2 subpavings", "#d62728", "rect");
    room_legend(p);
    bool drawn = false;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (cf[i].pos[0] != r1 || out[i].robots.size() < 2) continue;
      draw_boxes(p, out[i].robots[1], "#d62728");
      if (!drawn) {
        draw_boxes(p, out[i].robots[0], "#1f5fbf");
        p.marker(out[i].robots[0].truth[0], out[i].robots[0].truth[1], "o", "#1f5fbf", 12);
        drawn = true;
      }
    }
  }
  (void)f.write(fig("fig5_reduced.svg"));
  body_.image("figure 5", "fig5_reduced.svg");
}

void Study::estimates() {
  if (!outcomes("coop")) coop();
  if (!outcomes("reduced")) reduced();
  if (shard_only()) return;
  const auto& co = *outcomes("coop");
  const auto& re = *outcomes("reduced");
  section("Campaign 4: point estimates (tables III and IV)");
  std::vector<std::vector<std::string>> t3, t4, t4r1;
  for (int m = 0; m < kNumMethods; ++m) {
    t3.push_back(error_row(kMethods[m], errors(co, -1, m), &kT3[std::min(m, 3)]));
    t4.push_back(error_row(kMethods[m], errors(re, 1, m), &kT4[std::min(m, 3)]));
    t4r1.push_back(error_row(kMethods[m], errors(re, 0, m), nullptr));
  }
  Markdown a, b, c;
  a.table(kErrHeader, t3);
  b.table(kErrHeader, t4);
  c.table(kErrHeader, t4r1);
  body_.paragraph("Table III: both robots, full visibility, ours (paper).");
  body_.paragraph(a.str().substr(1));
  body_.paragraph("Table IV: robot R2 in the reduced-visibility case, ours (paper).");
  body_.paragraph(b.str().substr(1));
  body_.paragraph("Robot R1 in the reduced-visibility case (no paper table; curves of figure 6).");
  body_.paragraph(c.str().substr(1));
  body_.paragraph(
      "LM is a Levenberg-Marquardt weighted least squares over all observations (image points, ranges, altitude, "
      "roll, pitch and the compass as pseudo-measurements, each weighted by the inverse half-width of its "
      "interval), run as block Gauss-Seidel rounds of boundloc::refine_pose (each robot in turn, the other fixed at "
      "its current estimate). Interval + LM starts at the CoB and is clamped to the hull; LM from truth and from "
      "the room centre (the centre of the prior box: x = 0, y = 4 m, measured z, roll, pitch and compass heading; "
      "and the same with heading 0, i.e. facing +x, away from the landmarks) are unconstrained. The paper's "
      "LM (bad guess) row is shown beside both room-centre rows.");
  std::fprintf(out_, "Table III (both robots, full visibility)\n%sTable IV (R2, reduced visibility)\n%s",
               a.str().c_str(), b.str().c_str());
  report::SvgFigure f(2, 2, 520, 400);
  f.row_heights({400, 448});  // the bottom row also holds the legend (three rows below the axes)
  f.title("Fig. 6: cumulative distribution of the point-estimate errors, reduced visibility (" +
              std::to_string(re.size()) + " configurations)",
          "Fraction of configurations with an error up to the abscissa; axis cut at 1.5 x the largest 95th "
          "percentile of the first three methods");
  const char* colors[kNumMethods] = {"#1f5fbf", "#000", "#d62728", "#2a2", "#999"};
  const char* dashes[kNumMethods] = {"2,3", "", "6,3", "1,2", "4,4"};
  for (int r = 0; r < 2; ++r)
    for (int q = 0; q < 2; ++q) {
      double xmax = 0;
      for (int m = 0; m < 3; ++m)
        xmax = std::max(xmax, 1.5 * summarize(errors(re, r, m)[static_cast<std::size_t>(q)]).p95);
      if (!(xmax > 0)) xmax = 1;
      report::SvgPanel p(0, xmax, 0, 1.02,
                         std::string("R") + std::to_string(r + 1) + (q == 0 ? " horizontal" : " heading") + " error",
                         q == 0 ? "horizontal error (cm)" : "heading error (deg)", "fraction of configurations");
      p.compact_ticks(true);
      p.tick_steps(0, 0.2);
      for (int m = 0; m < kNumMethods; ++m) {
        std::vector<double> xs, fs;
        report::ecdf(errors(re, r, m)[static_cast<std::size_t>(q)], xs, fs);
        std::vector<double> sx, sy;  // staircase
        for (std::size_t i = 0; i < xs.size(); ++i) {
          sx.push_back(xs[i]);
          sy.push_back(i ? fs[i - 1] : 0.0);
          sx.push_back(xs[i]);
          sy.push_back(fs[i]);
        }
        p.line(sx, sy, colors[m], 1.5, dashes[m]);
        if (r == 1) p.legend(kMethods[m], colors[m], std::string("line:") + dashes[m]);
      }
      p.legend_below(true);  // never over the curves
      f.add(p);
    }
  (void)f.write(fig("fig6_cdf.svg"));
  body_.image("figure 6", "fig6_cdf.svg");
}

void Study::timing() {
  if (!outcomes("coop")) coop();
  const auto& c30 = *outcomes("coop");
  const auto& c60 = run("coop60", CampaignKind::Coop, 0.06, false, {});
  if (shard_only()) return;
  section("Campaign 5: timing at epsilon 30 mm and 60 mm");
  std::vector<std::vector<std::string>> rows;
  const double paper_ms[2] = {200, 32};
  const std::vector<Outcome>* both[2] = {&c30, &c60};
  for (int e = 0; e < 2; ++e) {
    std::vector<double> ms, boxes, w;
    for (const Outcome& o : *both[e]) {
      if (o.status == SolveStatus::InvalidProblem) continue;
      ms.push_back(static_cast<double>(o.solve_us) / 1000.0);
      boxes.push_back(static_cast<double>(o.boxes_processed));
    }
    const auto wd = widths(*both[e], -1);
    const Summary s = summarize(ms), b = summarize(boxes), wx = summarize(wd[0]);
    rows.push_back({e == 0 ? "30 mm" : "60 mm", wall(s.mean, 2) + " (" + fmt(paper_ms[e], 0) + ")", wall(s.p95, 2),
                    wall(s.max, 2), fmt(b.mean, 0), fmt(b.max, 0), fmt(wx.mean, 1)});
  }
  Markdown t;
  t.table({"epsilon", "mean ms (paper)", "95 % ms", "max ms", "mean boxes", "max boxes", "mean x width (cm)"}, rows);
  body_.paragraph(
      "Solver time per two-robot configuration (full visibility, " + std::to_string(c30.size()) +
      " configurations), measured by the solver's clock (wall time) around solve() while the campaign ran on " +
      (opt_.wallclock ? std::to_string(opt_.threads) : std::string("-")) +
      " threads (0 = all cores); the paper's times are single-threaded on a 2014 2.8 GHz Core i7.");
  emit_table(t.str());
}

void Study::trajectory() {
  std::vector<Problem> problems;
  std::vector<TrajectoryEpoch> ep;
  trajectory_problems(opt_, problems, ep);
  std::vector<Outcome> as_outcomes(ep.size(), placeholder());
  runs("trajectory", as_outcomes, [&](std::size_t e, Outcome& o) {
    o = solve_and_evaluate(problems[e], {ep[e].truth[0], ep[e].truth[1]}, false, true);
  });
  check_robots(*ledger_, "trajectory", as_outcomes, std::vector<std::size_t>(ep.size(), 2));
  if (shard_only()) return;
  for (std::size_t e = 0; e < ep.size(); ++e) {
    ep[e].interval = as_outcomes[e];
    ep[e].bound_violations = as_outcomes[e].bound_violations;
  }
  trajectory_ekf(problems, ep);
  check("trajectory", as_outcomes);
  section("Campaign 6: trajectory, biased and correlated tracking errors, EKF (table V)");
  std::array<std::vector<double>, 2> cob, ilm, ekf, ekf_fail, ekf_ok;
  std::vector<double> wx, wy;
  std::vector<std::string> empty_t, fail_rows;
  std::size_t fail_empty = 0, fail_contained = 0, fail_missed = 0, n_fail = 0;
  for (const auto& e : ep) {
    const bool ok = solved(e.interval);
    if (e.bound_violations) {
      ++n_fail;
      if (!ok) ++fail_empty;
      else {
        bool all = true;
        for (const auto& r : e.interval.robots) all = all && r.contained;
        if (all) ++fail_contained;
        else ++fail_missed;
      }
    }
    if (!ok) empty_t.push_back(fmt(e.t_s, 1));
    for (std::size_t k = 0; k < 2; ++k) {
      const Pose& tr = e.truth[k];
      const double he = 100 * horizontal_error(e.ekf[k], tr), ye = kRad2Deg * heading_error(e.ekf[k], tr);
      ekf[0].push_back(he);
      ekf[1].push_back(ye);
      (e.bound_violations ? ekf_fail : ekf_ok)[0].push_back(he);
      (e.bound_violations ? ekf_fail : ekf_ok)[1].push_back(ye);
      if (!ok) continue;
      const RobotOutcome& r = e.interval.robots[k];
      cob[0].push_back(100 * horizontal_error(r.center, tr));
      cob[1].push_back(kRad2Deg * heading_error(r.center, tr));
      ilm[0].push_back(100 * horizontal_error(r.interval_lm, tr));
      ilm[1].push_back(kRad2Deg * heading_error(r.interval_lm, tr));
      wx.push_back(100 * r.hull[pose::kX].diam());
      wy.push_back(100 * r.hull[pose::kY].diam());
    }
  }
  Markdown t;
  t.table(kErrHeader, {error_row("Interval (CoB)", cob, &kT5[0]), error_row("Interval + LM", ilm, nullptr),
                       error_row("EKF", ekf, &kT5[1]), error_row("EKF, tracking-failure epochs", ekf_fail, nullptr),
                       error_row("EKF, other epochs", ekf_ok, nullptr)});
  std::string empties;
  for (const auto& s : empty_t) empties += (empties.empty() ? "" : ", ") + s;
  body_.paragraph(
      "Two robots fly along x for " + fmt(ep.back().t_s, 1) + " s at 10 Hz (" + std::to_string(ep.size()) +
      " epochs): R1 along y = 2.0 m, R2 along y = 3.2 m (both with a 0.15 m lateral sway), from x = -2.4 m to "
      "2.4 m, both seeing the three landmarks. Image-point errors are a constant bias (within +-0.25 px) plus a "
      "first-order Gauss-Markov process (time constant 1 s, sigma 0.15 px), clipped to +-0.49 px; range errors "
      "a bias within +-2 cm plus white noise within +-2.5 cm; compass errors a bias within +-10 deg plus white "
      "noise within +-8 deg. Tracking fails beyond the +-0.5 px bound at t = 2.0-2.2 s (R1, landmark 1, 2.5 px), "
      "t = 15.9-16.1 s (R1, landmark 3, 8 px) and t = 19.8-20.4 s (R2, landmark 2, 6 px). The EKF (state x, y, yaw, "
      "vx, vy per robot, constant velocity) uses the same measurements with standard deviations half-width / "
      "sqrt(3) and starts at the true pose. Errors over both robots, ours (paper's experiment); interval "
      "statistics over the non-empty epochs.");
  body_.paragraph(t.str().substr(1));
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Epochs with a violated bound: %zu; of these the interval method proved %zu inconsistent (empty), "
                "%zu still contained both truths, %zu were non-empty but missed a truth. Empty epochs at t = %s s. "
                "Mean domain width: x %.1f cm, y %.1f cm (paper's experiment: 36 cm and 17 cm).",
                n_fail, fail_empty, fail_contained, fail_missed, empties.empty() ? "(none)" : empties.c_str(),
                summarize(wx).mean, summarize(wy).mean);
  body_.paragraph(buf);
  std::fprintf(out_, "%s%s\n", t.str().c_str(), buf);

  report::SvgFigure f(3, 2, 480, 300);
  f.row_heights({300, 320});  // the bottom row also holds the legend below the axes
  f.title("Fig. 8: trajectory campaign, pose domain bounds, CoB and EKF estimates minus the truth over time",
          "Two robots flying along x at 10 Hz; shaded: epochs with a measurement beyond its bound (tracking "
          "failure); gaps in the bounds: epochs proved inconsistent (empty)");
  const char* comp[3] = {"x", "y", "yaw"};
  const char* unit[3] = {"cm", "cm", "deg"};
  const std::size_t idx[3] = {pose::kX, pose::kY, pose::kYaw};
  for (std::size_t k = 0; k < 2; ++k)
    for (int c = 0; c < 3; ++c) {
      const double sc = c < 2 ? 100.0 : kRad2Deg;
      std::vector<double> ts, lo, hi, cb, ek;
      double ymax = 1;
      for (const auto& e : ep) {
        const double tv = e.truth[k][idx[c]];
        ts.push_back(e.t_s);
        const bool ok = solved(e.interval);
        const RobotOutcome* r = ok ? &e.interval.robots[k] : nullptr;
        const double nan = std::nan("");
        lo.push_back(r ? sc * (r->hull[idx[c]].lb() - tv) : nan);
        hi.push_back(r ? sc * (r->hull[idx[c]].ub() - tv) : nan);
        cb.push_back(r ? sc * (r->center[idx[c]] - tv) : nan);
        double d = e.ekf[k][idx[c]] - tv;
        if (c == 2) d = std::remainder(d, 2 * std::numbers::pi);
        ek.push_back(sc * d);
        if (r) ymax = std::max({ymax, std::fabs(lo.back()), std::fabs(hi.back())});
      }
      ymax = std::min(ymax * 1.1, c < 2 ? 80.0 : 10.0);
      // Epochs where a curve leaves the panel (the EKF's peaks): named in the axis label.
      std::string off;
      double t_first = -1, t_last = -1, peak = 0;
      bool only_ekf = true;
      for (std::size_t i = 0; i < ts.size(); ++i) {
        double a = 0;
        for (double v : {lo[i], hi[i], cb[i], ek[i]})
          if (std::isfinite(v)) a = std::max(a, std::fabs(v));
        if (a <= ymax) continue;
        for (double v : {lo[i], hi[i], cb[i]})
          if (std::isfinite(v) && std::fabs(v) > ymax) only_ekf = false;
        if (t_first < 0) t_first = ts[i];
        t_last = ts[i];
        peak = std::max(peak, a);
      }
      if (t_first >= 0)
        off = std::string(only_ekf ? "; EKF" : "; curves") + " off scale at t = " + fmt(t_first, 1) +
              (t_last > t_first ? "-" + fmt(t_last, 1) : std::string()) + " s (peak " + fmt(peak, 1) + " " + unit[c] +
              ")";
      report::SvgPanel p(0, ep.back().t_s, -ymax, ymax, "R" + std::to_string(k + 1) + " " + comp[c] + " minus truth",
                         "t (s)" + off, std::string(comp[c]) + " error (" + unit[c] + ")");
      p.compact_ticks(true);
      p.tick_steps(ep.back().t_s >= 15.0 ? 5.0 : 0.0, 0);  // 5 s steps on the full 30 s flight
      p.legend_below(true);
      for (const auto& e : ep)
        if (e.bound_violations) p.rect(e.t_s - 0.05, e.t_s + 0.05, -ymax, ymax, "#fc8", "none", 0.6);
      p.line(ts, lo, "#1f5fbf", 1.2);
      p.line(ts, hi, "#1f5fbf", 1.2);
      p.line(ts, cb, "#000", 1.0);
      p.line(ts, ek, "#d62728", 1.0, "4,2");
      std::vector<double> zero(ts.size(), 0.0);
      p.line(ts, zero, "#888", 0.6, "1,2");
      if (k == 1) {
        p.legend("domain bounds", "#1f5fbf");
        p.legend("CoB", "#000");
        p.legend("EKF", "#d62728", "line:4,2");
        p.legend("bound violated", "#fc8", "rect");
      }
      f.add(p);
    }
  (void)f.write(fig("fig8_trajectory.svg"));
  body_.image("figure 8", "fig8_trajectory.svg");
}

void Study::joint() {
  if (!outcomes("coop")) coop();
  if (!outcomes("reduced")) reduced();
  const auto& cj = run("coop_joint", CampaignKind::Coop, opt_.epsilon_m, false, {}, nullptr, SearchMode::Joint);
  const auto& rj = run("reduced_joint", CampaignKind::Reduced, opt_.epsilon_m, false, {}, nullptr, SearchMode::Joint);
  if (shard_only()) return;
  section("Joint search: campaigns 2 and 3 with the paper's joint SIVIA");
  const char* names[3] = {"x (cm)", "y (cm)", "yaw (deg)"};
  auto rows = [&](const std::vector<Outcome>& dec, const std::vector<Outcome>& jnt, int robot, const Paper3* paper) {
    const auto wd = widths(dec, robot), wj = widths(jnt, robot);
    std::vector<std::vector<std::string>> r;
    for (int c = 0; c < 3; ++c) {
      const Summary a = summarize(wd[static_cast<std::size_t>(c)]), b = summarize(wj[static_cast<std::size_t>(c)]);
      r.push_back({names[c], fmt(a.min), fmt(b.min), fmt(paper[c].min), fmt(a.mean), fmt(b.mean), fmt(paper[c].mean),
                   fmt(a.max), fmt(b.max), fmt(paper[c].max)});
    }
    return r;
  };
  auto mean_ms = [&](const std::vector<Outcome>& v) {
    std::vector<double> t;
    for (const Outcome& o : v) t.push_back(static_cast<double>(o.solve_us) / 1000.0);
    return wall(summarize(t).mean, 2);
  };
  const std::vector<std::string> hdr{"width",      "min dec.",   "min joint", "min paper", "mean dec.",
                                     "mean joint", "mean paper", "max dec.",  "max joint", "max paper"};
  Markdown a, b;
  a.table(hdr, rows(*outcomes("coop"), cj, -1, kT1Coop));
  b.table(hdr, rows(*outcomes("reduced"), rj, 1, kT2));
  body_.paragraph(
      "The same configurations and measurements solved by the decoupled search (default, above) and by "
      "the joint SIVIA over both robots' boxes (SearchMode::Joint, the paper's algorithm), beside the "
      "paper. Mean solve time: full visibility " +
      mean_ms(*outcomes("coop")) + " ms decoupled, " + mean_ms(cj) + " ms joint; reduced visibility " +
      mean_ms(*outcomes("reduced")) + " ms decoupled, " + mean_ms(rj) + " ms joint.");
  body_.paragraph("Table I right (both robots, full visibility):");
  body_.paragraph(a.str().substr(1));
  body_.paragraph("Table II (R2, reduced visibility):");
  body_.paragraph(b.str().substr(1));
  std::fprintf(out_, "%s%s", a.str().c_str(), b.str().c_str());
}

Markdown Study::report(const std::string& command, double wall_s) const {
  Markdown m;
  m.heading(1, "boundloc simulation study (paper section V)");
  m.paragraph("Written by `boundloc-sim`; every number below is ours, the paper's value in parentheses. Command: `" +
              command + "`, wall time " + wall(wall_s, 1) + " s, " + std::to_string(configs_) +
              " configurations, seed " + std::to_string(opt_.seed) + ".");
  m.heading(2, "Geometry and sensors");
  const Room room = paper_room();
  std::string lms;
  for (const auto& l : room.landmarks)
    lms += (lms.empty() ? "" : ", ") + ("(" + fmt(l[0], 2) + ", " + fmt(l[1], 2) + ", " + fmt(l[2], 2) + ")");
  SensorBounds b;
  m.paragraph(
      "Room x in [" + fmt(room.x_min, 1) + ", " + fmt(room.x_max, 1) + "] m, y in [" + fmt(room.y_min, 1) + ", " +
      fmt(room.y_max, 1) +
      "] m (the prior box of x and y). Base station at the origin (middle of the south wall), "
      "landmarks (exactly known) at " +
      lms +
      " m on the north wall. Test positions: 5 columns x = -3, -1.5, 0, 1.5, "
      "3 m times 10 rows y = 1.0, 1.5, ..., 5.5 m (" +
      std::to_string(used_positions(opt_.n_positions).size()) +
      " used here); altitude 1.5 m +- 0.25 m, roll and pitch within +-2 deg, heading towards the middle of the "
      "landmarks' bearings +- 3 deg, drawn once per position (redrawn until the three landmarks are at least 10 px "
      "inside the image). Camera: the default forward-looking pinhole of problem-v1 (fx = fy = 550 px, "
      "640 x 480, principal point (320, 240)); every landmark a robot is said to see projects inside the image with "
      "Z_c > 0 (checked per configuration). Error bounds: ranges (base and inter-robot) +-" +
      fmt(100 * b.range_m, 0) + " cm, image points +-" + fmt(b.pixel_px, 1) + " px, compass heading +-" +
      fmt(b.yaw_rad * kRad2Deg, 0) + " deg, altitude +-" + fmt(1000 * b.z_m, 0) + " mm, roll and pitch +-" +
      fmt(b.roll_pitch_rad * kRad2Deg, 3) +
      " deg. Errors are drawn uniformly within 0.999 of each bound (SplitMix64, seeded per configuration), and each "
      "interval is rounded outward. Solver: boundloc::Solver with its default settings (" +
      std::string(opt_.mode == SearchMode::Joint ? "joint search (the paper's)" : "decoupled search") +
      ", polar projection contractor), epsilon 30 mm on x, y and 0.03 rad on yaw, epsilon_rel " +
      fmt(opt_.epsilon_rel, 2) + ", no box budget, no deadline.");
  m.heading(2, "How to run");
  m.code(
      "cmake -S . -B build/sim -G Ninja -DCMAKE_BUILD_TYPE=Release\n"
      "cmake --build build/sim -j2 --target boundloc-sim\n"
      "build/sim/sim_host/sim/boundloc-sim all --threads 2 --out docs/report   # this report (README.md + SVGs)\n"
      "build/sim/sim_host/sim/boundloc-sim coop --threads 2    # one campaign: single coop reduced estimates\n"
      "                                                        #   timing trajectory (writes <out>/<name>.md;\n"
      "                                                        #   without --out: build/sim/report)\n"
      "build/sim/sim_host/sim/boundloc-sim export reduced --dir /tmp/reduced   # problem files with truth\n",
      "sh");
  m.heading(2, "Why our numbers differ from the paper's");
  m.paragraph(
      "- The paper does not give its room, landmark or test-position coordinates, nor its camera; ours are read off "
      "figure 3 and chosen so that every robot sees the three landmarks. Domain widths scale with the geometry "
      "(distance to the landmarks, their angular spread, the base-range conditioning near x = 0), so the tables "
      "agree in shape and order of magnitude, not digit for digit.\n"
      "- The paper's altitude, roll and pitch are exactly known in simulation; ours are nearly known (see the bounds "
      "above), which widens the domains slightly.\n"
      "- Our solver is boundloc's decoupled any-time SIVIA (per-robot boxes coupled through the inter-robot range) "
      "with outward-rounded interval arithmetic, not the paper's joint SIVIA with HC4; the subpavings differ in "
      "their epsilon artefacts (max columns).\n"
      "- LM here weights each residual by the inverse half-width of its interval and was not further hand-tuned "
      "as the paper's was; the room-centre start uses the compass heading (a bounded prior), so it fails far less "
      "often than the paper's bad guess, and the heading-0 start shows the paper's kind of failure.\n"
      "- Timing: this machine (" +
      cpu_model() +
      "), shared with other jobs while the campaign ran, and a C++20 "
      "implementation with cheap polar contractors, against the paper's 2014 single-threaded implementation on a "
      "2.8 GHz Core i7.\n"
      "- Campaign 6 is a simulation in the spirit of the paper's experiment (section V-C), not its flight data.");
  m.heading(2, "Guarantee");
  std::string lines;
  for (const auto& l : checks_) lines += l + "\n";
  lines += "total guarantee violations: " + std::to_string(violations_) + "\n";
  m.code(lines);
  m.append(body_);
  return m;
}

void Study::tracking() {
  const TrackingSequence kSequences[3] = {TrackingSequence::TableV, TrackingSequence::Dropouts,
                                          TrackingSequence::Occlusions};
  const char* const kSequenceNames[3] = {"table V", "dropouts", "occlusions"};
  std::vector<std::vector<TrackingEpoch>> flights(3);
  runs(
      "tracking", flights, [&](std::size_t i, std::vector<TrackingEpoch>& f) { f = run_tracking(opt_, kSequences[i]); },
      false);  // one flight at a time, as the solve times have always been measured
  if (shard_only()) return;
  section("Campaign 7: set-membership tracking of campaign 6 (issue 13)");
  const std::vector<MotionBounds> motion = trajectory_motion(opt_);
  const std::array<double, 3> rates = trajectory_truth_rates(opt_);
  std::vector<std::vector<std::string>> rows;
  std::size_t bad = 0, epochs_run = 0;
  for (std::size_t f = 0; f < 3; ++f) {
    const bool dropouts = f > 0;
    const std::vector<TrackingEpoch>& ep = flights[f];
    epochs_run += ep.size();
    std::size_t lost = 0;
    for (const auto& e : ep) lost += e.camera_lost[0] + e.camera_lost[1];
    for (const bool tracked : {false, true}) {
      double boxes = 0, processed = 0, ms = 0, ms_max = 0;
      std::vector<double> wx, wy, wyaw;
      std::size_t available = 0, available_lost = 0, empty = 0, out_premise = 0, out_all = 0, violations = 0, n = 0;
      for (const auto& e : ep) {
        processed += static_cast<double>(tracked ? e.tracked_boxes : e.alone_boxes);
        ms += tracked ? e.tracked_ms : e.alone_ms;
        ms_max = std::max(ms_max, tracked ? e.tracked_ms : e.alone_ms);
        violations += tracked && e.path == TrackPath::Violation;
        const bool premise = tracked ? e.premise_tracked : e.premise_alone;
        bool any_empty = false;
        for (std::size_t k = 0; k < 2; ++k) {
          const TrackedRobot& r = (tracked ? e.tracked : e.alone)[k];
          ++n;
          if (!r.nonempty) {
            any_empty = true;
            if (premise) ++out_premise;
            ++out_all;
            continue;
          }
          boxes += static_cast<double>(r.n_boxes);
          wx.push_back(100 * r.wx);
          wy.push_back(100 * r.wy);
          wyaw.push_back(kRad2Deg * r.wyaw);
          const bool usable = r.wx <= 1.0 && r.wy <= 1.0;
          available += usable;
          available_lost += usable && e.camera_lost[k];
          if (!r.contained) {
            ++out_all;
            if (premise) ++out_premise;
          }
        }
        empty += any_empty;
      }
      bad += out_premise;
      const auto mean = [](const std::vector<double>& v) {
        double s = 0;
        for (double x : v) s += x;
        return v.empty() ? 0.0 : s / static_cast<double>(v.size());
      };
      const double ne = static_cast<double>(ep.size());
      rows.push_back({kSequenceNames[f], tracked ? "tracked" : "alone", std::to_string(ep.size()),
                      fmt(boxes / std::max<double>(1.0, static_cast<double>(wx.size())), 1), fmt(processed / ne, 0),
                      wall(ms / ne, 2) + " / " + wall(ms_max, 1), fmt(mean(wx), 1), fmt(mean(wy), 1),
                      fmt(mean(wyaw), 1),
                      fmt(100.0 * static_cast<double>(available) / static_cast<double>(n), 1) +
                          (dropouts ? " (" + std::to_string(available_lost) + " of " + std::to_string(lost) + ")" : ""),
                      std::to_string(empty), std::to_string(out_premise), std::to_string(out_all),
                      tracked ? std::to_string(violations) : "-"});
    }
  }
  violations_ += bad;
  configs_ += epochs_run;
  char line[256];
  std::snprintf(line, sizeof line, "tracking: %zu epochs, truth outside a guaranteed domain: %zu", epochs_run, bad);
  checks_.push_back(line);
  std::fprintf(out_, "%s\n", line);
  Markdown t;
  t.table({"trajectory", "solved", "epochs", "boxes / robot", "boxes processed", "time ms mean / max", "width x cm",
           "width y cm", "width yaw deg", "available % (robot-epochs without camera)", "empty epochs",
           "truth outside, premise holds", "truth outside, all", "violations reported"},
          rows);
  body_.paragraph(
      "The epochs of campaign 6 solved alone and with the tracker (boundloc/tracker.hpp): each robot's domain "
      "carried from the previous epoch with motion bounds of " +
      fmt(motion[0].max_speed_mps, 1) + " m/s horizontal, " + fmt(motion[0].max_vertical_speed_mps, 1) +
      " m/s vertical, " + fmt(motion[0].max_yaw_rate_rps, 1) + " rad/s yaw (the truth's largest: " + fmt(rates[0], 3) +
      " m/s, " + fmt(rates[1], 3) + " m/s, " + fmt(rates[2], 3) +
      " rad/s), each epoch searched as alone, keeping only the boxes that meet the dilated carried "
      "subpaving (RobotSeed::filter). `dropouts`: the same flight with each robot's camera lost for 1-3 s "
      "windows, 2-5 s "
      "apart (ranges kept); `occlusions`: each robot loses each landmark's image point on its own for 1-3 s "
      "windows, 1-4 s apart (the column in parentheses counts the robot-epochs that see none). Available: robot-epochs "
      "with a domain of at most 1 m in x and y. The premise of the "
      "guarantee: every bound of the epoch holds (alone), and of every epoch since the tracker's last reset "
      "(tracked); campaign 6 has epochs with tracking failures beyond the bound, so `truth outside, all` may "
      "count epochs after them. Widths and boxes are over the robot-epochs with a domain.");
  emit_table(t.str());
  visibility_table(flights, kSequenceNames);
}

void Study::visibility_table(const std::vector<std::vector<TrackingEpoch>>& flights, const char* const* names) {
  // Every flight, then all of them pooled (the figure's robot-epochs).
  std::vector<TrackingEpoch> pooled;
  for (const auto& f : flights) pooled.insert(pooled.end(), f.begin(), f.end());
  std::vector<std::vector<std::string>> rows;
  std::array<std::array<VisibilityClass, kVisibilityClasses>, 2> all{};
  const char* const class_names[kVisibilityClasses] = {"0", "1", "2", "3"};
  const double eps_rel = opt_.epsilon_rel;
  for (std::size_t f = 0; f <= flights.size(); ++f) {
    const bool is_pooled = f == flights.size();
    const std::vector<TrackingEpoch>& ep = is_pooled ? pooled : flights[f];
    const std::array<VisibilityClass, kVisibilityClasses> by[2] = {visibility_classes(ep, false),
                                                                   visibility_classes(ep, true)};
    if (is_pooled) all = {by[0], by[1]};
    for (std::size_t c = 0; c < kVisibilityClasses; ++c)
      for (std::size_t w = 0; w < 2 && by[0][c].robot_epochs > 0; ++w) {  // a class the flight never sees: no row
        const VisibilityClass& v = by[w][c];
        const bool some = v.robot_epochs > 0, dom = v.with_domain > 0;
        const auto mp = [&](const report::Summary& x, double scale, int digits) {
          return dom ? fmt(scale * x.mean, digits) + " / " + fmt(scale * x.p95, digits) : std::string("-");
        };
        rows.push_back({is_pooled ? "all three" : names[f], class_names[c], w ? "tracked" : "alone",
                        std::to_string(v.robot_epochs), std::to_string(v.with_domain),
                        some ? wall(v.epoch_ms.mean, 2) + " / " + wall(v.epoch_ms.p95, 2) : "-",
                        some ? fmt(v.processed_mean, 0) : "-",
                        some && v.processed_mean > 0 ? wall(1000 * v.epoch_ms.mean / v.processed_mean, 1) : "-",
                        dom ? fmt(v.boxes_mean, 1) : "-", mp(v.wx_m, 100, 1), mp(v.wy_m, 100, 1),
                        mp(v.wyaw_rad, kRad2Deg, 1), std::to_string(v.outside_premise), std::to_string(v.outside_all)});
      }
  }
  Markdown t;
  t.table({"trajectory", "landmarks in view", "solved", "robot-epochs", "with a domain",
           "time ms per epoch mean / p95 (joint)", "boxes processed per epoch (joint)", "us per box processed",
           "boxes / robot", "width x cm mean / p95", "width y cm mean / p95", "width yaw deg mean / p95",
           "truth outside, premise holds", "truth outside, all"},
          rows);
  body_.heading(3, "Campaign 7 by visibility class (issue 15)");
  std::fprintf(out_, "\n### Campaign 7 by visibility class (issue 15)\n");
  body_.paragraph(
      "Every robot-epoch of the three flights classed by the "
      "landmarks in that robot's view: the landmarks with an image point in the epoch's problem (after the "
      "dropouts and occlusions; 3 = all three; a class a flight never has gets no row). Both robots are solved in one "
      "call (decoupled search), so time "
      "and boxes processed are the epoch's, counted once for each of its robot-epochs in the class; boxes, "
      "widths and truths outside are the robot's own (widths and boxes over the robot-epochs with a domain; "
      "`truth outside` counts an empty domain too). The relative stop (solver.epsilon_rel = " +
      fmt(eps_rel, 2) + ") reads the enclosure: with no landmark in view it stops boxes at " +
      fmt(100 * eps_rel * all[0][0].wx_m.mean, 1) + " cm alone (of a " + fmt(100 * all[0][0].wx_m.mean, 0) +
      " cm wide domain) and at " + fmt(100 * eps_rel * all[1][0].wx_m.mean, 1) + " cm tracked (" +
      fmt(100 * all[1][0].wx_m.mean, 0) + " cm), " +
      (eps_rel * all[1][0].wx_m.mean < opt_.epsilon_m
           ? "below epsilon " + fmt(100 * opt_.epsilon_m, 0) +
                 " cm, so tracked epochs are paved down to that absolute epsilon"
           : "above epsilon " + fmt(100 * opt_.epsilon_m, 0) + " cm, so the relative stop governs there too") +
      ". The time per box processed has its own column; the tracked search's per-box work (the filter tests "
      "and the carry) is profiled in docs/benchmarks.md.");
  emit_table(t.str());

  report::SvgFigure svg(2, 2, 420, 300);
  svg.title("Campaign 7 by landmarks in view: alone vs tracked",
            "Robot-epochs of the three flights pooled (table V, dropouts, occlusions); means; time and boxes "
            "processed are the epoch's (joint solve of both robots)");
  const char* colors[2] = {"#b0b0b0", "#1f5fbf"};
  const auto panel = [&](const std::string& title, const std::string& ylabel, auto value, int digits, bool timed) {
    double top = 0;
    for (std::size_t w = 0; w < 2; ++w)
      for (std::size_t c = 0; c < kVisibilityClasses; ++c)
        if (all[w][c].with_domain > 0) top = std::max(top, value(all[w][c]));
    if (timed && !opt_.wallclock) top = 0;
    report::SvgPanel p(-0.5, 3.5, 0, top > 0 ? 1.15 * top : 1.0, title, "landmarks in view", ylabel);
    p.tick_steps(1, 0);
    p.compact_ticks(true);
    for (std::size_t w = 0; w < 2; ++w) {
      for (std::size_t c = 0; c < kVisibilityClasses; ++c) {
        if (all[w][c].with_domain == 0 || top == 0) continue;
        const double x0 = static_cast<double>(c) - 0.38 + 0.38 * static_cast<double>(w);
        const double y = value(all[w][c]);
        p.rect(x0, x0 + 0.36, 0, y, colors[w], colors[w], 0.9);
        p.text(x0 + 0.18, y + 0.02 * top, fmt(y, digits), "#000", 9, "middle");
      }
      p.legend(w ? "tracked" : "alone", colors[w], "rect");
    }
    if (timed && !opt_.wallclock) p.legend("wall-clock times off (--no-wallclock)", "#000", "note");
    svg.add(p);
  };
  panel(
      "x width", "mean hull width x (cm)", [](const VisibilityClass& v) { return 100 * v.wx_m.mean; }, 0, false);
  panel(
      "yaw width", "mean hull width yaw (deg)", [](const VisibilityClass& v) { return kRad2Deg * v.wyaw_rad.mean; }, 1,
      false);
  panel(
      "time per epoch", "mean solve time (ms)", [](const VisibilityClass& v) { return v.epoch_ms.mean; }, 2, true);
  panel(
      "boxes processed per epoch", "mean boxes processed", [](const VisibilityClass& v) { return v.processed_mean; }, 0,
      false);
  (void)svg.write(fig("fig9_visibility.svg"));
  body_.image("figure 9", "fig9_visibility.svg");
}

void Study::validation() {
  std::vector<FlightStats> flights(opt_.flights);
  runs("validation", flights, [&](std::size_t i, FlightStats& f) { f = run_validation_flight(opt_, i); });
  if (shard_only()) return;
  section("Validation campaign: q-relaxed solving and tracking under fault models (issue 16)");
  const char* way_names[kWays] = {"alone, q = 0", "alone, q = 1", "tracked, q = 0"};
  const std::uint64_t q_of[kWays] = {0, 1, 0};
  std::vector<std::vector<std::string>> rows;
  std::size_t bad = 0, epochs = 0;
  double wall_ms = 0;
  auto pct = [](std::uint64_t a, std::uint64_t b) {
    return b == 0 ? std::string("-") : fmt(100.0 * static_cast<double>(a) / static_cast<double>(b), 2);
  };
  for (std::size_t m = 0; m < kFaultModels; ++m)
    for (std::size_t w = 0; w < kWays; ++w) {
      WayStats t;
      std::uint64_t n_flights = 0, n_epochs = 0, n_outliers = 0;
      for (const FlightStats& f : flights) {
        if (static_cast<std::size_t>(f.model) != m) continue;
        ++n_flights;
        n_epochs += f.epochs;
        n_outliers += f.outliers;
        const WayStats& s = f.ways[w];
        for (std::size_t c = 0; c < 3; ++c) {
          t.robot_epochs[c] += s.robot_epochs[c];
          t.empty[c] += s.empty[c];
          t.missed[c] += s.missed[c];
        }
        t.available += s.available;
        t.with_domain += s.with_domain;
        t.sum_wx += s.sum_wx;
        t.sum_wy += s.sum_wy;
        t.sum_wyaw += s.sum_wyaw;
        t.guarantee_violations += s.guarantee_violations;
        if (w == 0) {
          epochs += f.epochs;
          wall_ms += f.ms;
        }
      }
      bad += t.guarantee_violations;
      std::uint64_t beyond = 0, beyond_missed = 0, beyond_empty = 0, all = 0;
      for (std::size_t c = 0; c < 3; ++c) {
        all += t.robot_epochs[c];
        if (c <= q_of[w]) continue;
        beyond += t.robot_epochs[c];
        beyond_missed += t.missed[c];
        beyond_empty += t.empty[c];
      }
      const double nd = std::max<double>(1.0, static_cast<double>(t.with_domain));
      rows.push_back({to_string(static_cast<FaultModel>(m)), way_names[w], std::to_string(n_flights),
                      std::to_string(n_epochs), std::to_string(n_outliers), std::to_string(beyond),
                      pct(beyond_missed, beyond), pct(beyond_empty, beyond), pct(t.available, all),
                      fmt(100 * t.sum_wx / nd, 1), fmt(100 * t.sum_wy / nd, 1), fmt(kRad2Deg * t.sum_wyaw / nd, 1),
                      std::to_string(t.guarantee_violations)});
    }
  violations_ += bad;
  configs_ += epochs;
  char line[256];
  std::snprintf(line, sizeof line, "validation: %zu flights, %zu epochs, truth outside a guaranteed domain: %zu",
                flights.size(), epochs, bad);
  checks_.push_back(line);
  std::fprintf(out_, "%s\n", line);
  Markdown t;
  t.table(
      {"fault model", "solved", "flights", "epochs", "outliers injected", "robot-epochs beyond q", "missed beyond q %",
       "empty beyond q %", "available %", "width x cm", "width y cm", "width yaw deg", "truth outside, premise holds"},
      rows);
  body_.paragraph(
      "Flights of campaign 6 (" + std::to_string(opt_.trajectory_epochs) +
      " epochs at 10 Hz each, without its scheduled tracking failures), each with its own seed (the campaign "
      "seed and the flight's index) and fault model (flight f has model f mod 4): nominal (every bound holds), "
      "camera dropouts (1-3 s windows, 2-5 s apart, ranges kept), gross outliers (in 8 % of the epochs one "
      "measurement, in 3 % two: an image coordinate 1.5-12 px or a base range 0.15-0.6 m beyond its bound), and "
      "both. Every epoch solved alone (q = 0), alone q-relaxed (solver.max_outliers = 1) and with the tracker "
      "(q = 0). Beyond q: robot-epochs whose epoch has more than q violated bounds, where the guarantee does not "
      "apply; missed: the domain exists but does not contain the truth; empty: the solver proved a violation. "
      "Available: a domain of at most 1 m in x and y, over all robot-epochs; widths over the robot-epochs with a "
      "domain. The last column must be 0: a domain without the truth although at most q bounds (tracked: none "
      "since the tracker's last reset) were violated. Solve time " +
      wall(wall_ms / std::max<double>(1.0, static_cast<double>(epochs)), 2) + " ms per epoch (three solves).");
  emit_table(t.str());
}

}  // namespace boundloc::sim
