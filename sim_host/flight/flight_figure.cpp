// SPDX-License-Identifier: Apache-2.0
#include "flight_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "boundloc/report/svg.hpp"

namespace boundloc::flight {
namespace {

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

/// "1 epoch", "2 epochs".
std::string count(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

}  // namespace

bool covers_arena(const EpochRecord::R& r, const FigureScene& scene) {
  if (r.empty) return false;
  for (int k = 0; k < 2; ++k)
    if (r.h[k][0] > scene.arena[k][0] || r.h[k][1] < scene.arena[k][1]) return false;
  return true;
}

bool has_estimate(const EpochRecord::R& r, const FigureScene& scene) {
  return !r.empty && !covers_arena(r, scene) && std::isfinite(r.est[0]) && std::isfinite(r.est[1]);
}

// Top view of the arena (tags, UWB base, per-epoch (x, y) hulls of both robots, truth,
// estimates), then robot 1's x(t) and y(t) (domain band, truth, estimate). Legends sit
// below the axes, so nothing hides the data.
std::string flight_figure_svg(const std::vector<EpochRecord>& ep, const FigureScene& scene) {
  const char* col[2] = {"#1f5fbf", "#d46a00"};
  const double fig_w = 720;
  std::size_t outside = 0, robot_epochs = 0;
  for (const auto& e : ep)
    for (const auto& r : e.robots) {
      robot_epochs += 1;
      outside += r.have_truth && !r.inside ? 1 : 0;
    }
  const double t0 = ep.empty() ? 0.0 : static_cast<double>(ep.front().t_us) * 1e-6;
  const double t1 = ep.empty() ? 1.0 : static_cast<double>(ep.back().t_us) * 1e-6;
  report::SvgFigure fig(1, 3, fig_w, 300);
  fig.row_heights({800, 300, 300});
  fig.title(
      "Bundled flight: guaranteed pose domains of two UAVs along the trajectory",
      count(ep.size(), "epoch") + " over " + fmt("%.1f", t1 - t0) + " s (one per camera frame), " +
          (scene.use_deadline ? "solver deadline from the node configuration" : "no solver deadline (deterministic)") +
          "\ntruth outside its domain: " + std::to_string(outside) + " of " + count(robot_epochs, "robot-epoch"));

  report::SvgPanel& top =
      fig.add(report::SvgPanel(-3.7, 3.9, -4.1, 4.6, "Top view of the arena: (x, y) domains per epoch", "x (m)",
                               "y (m)", /*equal_aspect=*/true));
  top.compact_ticks(true);
  top.tick_steps(1.0, 1.0);
  top.legend_below(true);
  std::vector<std::string> notes;
  for (int ri = 1; ri >= 0; --ri) {  // robot 2's wide hulls underneath
    std::size_t whole = 0;
    double first_t = 0;
    for (const auto& e : ep) {
      if (static_cast<std::size_t>(ri) >= e.robots.size()) continue;
      const auto& r = e.robots[static_cast<std::size_t>(ri)];
      if (covers_arena(r, scene)) {  // would fill the arena like a background
        if (whole++ == 0) first_t = static_cast<double>(e.t_us) * 1e-6 - t0;
        continue;
      }
      if (!r.empty)
        top.rect(r.h[0][0], r.h[0][1], r.h[1][0], r.h[1][1], col[ri], col[ri], ri == 0 ? 0.08 : 0.02,
                 ri == 0 ? 0.6 : 0.2);
    }
    if (whole > 0)
      notes.insert(notes.begin(),
                   "robot " + std::to_string(ri + 1) +
                       (whole == 1 ? " at t = " + fmt("%.1f", first_t) + " s"
                                   : " in " + count(whole, "epoch") + " from t = " + fmt("%.1f", first_t) + " s") +
                       ": domain = the whole arena (the prior, not narrowed), not drawn, no estimate");
  }
  // The base anchor shares a mast with a tag: an outline under the tags keeps both visible.
  top.marker(scene.base_x, scene.base_y, "^o", "#1a8a1a", 7);
  top.text(scene.base_x - 0.12, scene.base_y - 0.32, "UWB base", "#1a8a1a", 10, scene.base_x > 0 ? "end" : "start");
  for (const auto& t : scene.tags) {
    top.marker(t.x, t.y, "s", "#000", 3.5);
    const bool right = t.x > 0;  // label towards the room's centre
    top.text(t.x + (right ? -0.12 : 0.12), t.y - 0.05, "tag " + std::to_string(t.id), "#000", 10,
             right ? "end" : "start");
  }
  for (int ri = 1; ri >= 0; --ri) {
    std::vector<double> xs, ys;
    for (const auto& e : ep)
      if (static_cast<std::size_t>(ri) < e.robots.size() && e.robots[static_cast<std::size_t>(ri)].have_truth) {
        xs.push_back(e.robots[static_cast<std::size_t>(ri)].truth[0]);
        ys.push_back(e.robots[static_cast<std::size_t>(ri)].truth[1]);
      }
    top.line(xs, ys, "#000", 1.2);
    for (const auto& e : ep) {
      if (static_cast<std::size_t>(ri) >= e.robots.size()) continue;
      const auto& r = e.robots[static_cast<std::size_t>(ri)];
      if (has_estimate(r, scene)) top.marker(r.est[0], r.est[1], ".", col[ri], 1.8);
      if (r.have_truth && !r.inside) top.marker(r.truth[0], r.truth[1], "o", "#e00", 5);
    }
  }
  top.legend("robot 1 domain, (x, y) hull per epoch (camera + UWB + autopilot)", col[0], "rect");
  top.legend("robot 2 domain (UWB + autopilot via coop, no camera)", col[1], "rect");
  top.legend("truth", "#000");
  top.legend("robot 1 estimate", col[0], ".");
  top.legend("robot 2 estimate", col[1], ".");
  top.legend("truth outside its domain (circled)", "#e00", "o");
  top.legend("AprilTag on a wall", "#000", "s");
  top.legend("UWB base anchor", "#1a8a1a", "^o");
  for (const auto& n : notes) top.legend(n, "#000", "note");

  static const char* names[2] = {"x", "y"};
  const double gap = std::numeric_limits<double>::quiet_NaN();  // breaks a band or a line
  for (int comp = 0; comp < 2; ++comp) {
    double lo = 1e9, hi = -1e9;
    for (const auto& e : ep)
      if (!e.robots.empty() && e.robots[0].have_truth) {
        lo = std::min(lo, e.robots[0].truth[comp]);
        hi = std::max(hi, e.robots[0].truth[comp]);
      }
    if (lo > hi) lo = -1.0, hi = 1.0;
    lo -= 0.5, hi += 0.5;
    std::vector<double> ts, blo, bhi, tt, tv, et, ev;
    std::size_t clipped = 0;
    for (const auto& e : ep) {
      if (e.robots.empty()) continue;
      const auto& r = e.robots[0];
      const double t = static_cast<double>(e.t_us) * 1e-6 - t0;
      if (r.have_truth) tt.push_back(t), tv.push_back(r.truth[comp]);
      ts.push_back(t), et.push_back(t);
      blo.push_back(r.empty ? gap : r.h[comp][0]), bhi.push_back(r.empty ? gap : r.h[comp][1]);
      ev.push_back(has_estimate(r, scene) ? r.est[comp] : gap);
      if (!r.empty) clipped += r.h[comp][0] < lo || r.h[comp][1] > hi ? 1 : 0;
    }
    std::string title = std::string("Robot 1 ") + names[comp] + "(t): domain, truth and estimate";
    if (clipped > 0) title += " (band clipped at the panel edge in " + count(clipped, "epoch") + ")";
    report::SvgPanel& p =
        fig.add(report::SvgPanel(0.0, std::max(t1 - t0, 1e-3), lo, hi, title, "time since the first frame (s)",
                                 std::string(names[comp]) + " (m)"));
    p.compact_ticks(true);
    p.legend_below(true);
    p.band(ts, blo, bhi, col[0], 0.3);
    p.line(tt, tv, "#000", 1.2);
    p.line(et, ev, col[0], 1.2, "3,2");
    p.legend("domain (hull of " + std::string(names[comp]) + " per epoch)", col[0], "rect");
    p.legend("truth", "#000");
    p.legend("estimate", col[0], "dash");
  }
  return fig.str();
}

}  // namespace boundloc::flight
