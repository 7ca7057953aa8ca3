// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "team.hpp"

namespace boundloc::flight {
namespace {

void add(std::string& s, const char* fmt, auto... a) {
  char b[1024];
  std::snprintf(b, sizeof b, fmt, a...);
  s += b;
}

bool concerns(const FaultLabel& f, std::int32_t id) {
  return f.robot == 0 || f.robot == id || (f.kind == "uwb_nlos" && f.other == id);
}

const char* fault_colour(const std::string& kind) {
  if (kind == "uwb_nlos") return "#f4a582";
  if (kind == "camera_dropout") return "#92c5de";
  if (kind == "coop_link_loss") return "#c2a5cf";
  return "#dddddd";
}

}  // namespace

std::string team_figure_svg(const TeamSummary& s) {
  const double W = 960, left = 70, right = 20, ph = 120, gap = 34;
  const int rows = 3;  // x, y, HPL
  const double H = 48 + static_cast<double>(s.robots.size()) * (rows * (ph + gap) + 20) + 40;
  double t1 = 0;
  for (const auto& r : s.robots)
    for (const auto& e : r.epochs) t1 = std::max(t1, static_cast<double>(e.t_us - kFlightStartUs) * 1e-6);
  t1 = std::max(1.0, std::ceil(t1));
  auto X = [&](double ts) { return left + (W - left - right) * ts / t1; };
  std::string o;
  add(o,
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" "
      "font-size=\"11\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
      W, H);
  add(o,
      "<text x=\"%.0f\" y=\"16\" font-size=\"13\">Each robot's own domain (hull: grey; red: the labels put the epoch "
      "beyond q), truth black; HPL (blue, red when flagged) vs the alert limit</text>\n",
      left);
  add(o,
      "<text x=\"%.0f\" y=\"32\">shaded: UWB NLOS (orange), camera dropout (blue), radio link loss (violet); a "
      "red vertical line: empty domain</text>\n",
      left);
  double y0 = 48;
  for (const auto& r : s.robots) {
    for (int row = 0; row < rows; ++row) {
      const double top = y0 + row * (ph + gap) + 14;
      // Range of the panel.
      double lo = 1e9, hi = -1e9;
      for (const auto& e : r.epochs) {
        if (row < 2) {
          if (e.have_truth) lo = std::min(lo, e.truth[row]), hi = std::max(hi, e.truth[row]);
          if (!e.empty) lo = std::min(lo, e.h[row][0]), hi = std::max(hi, e.h[row][1]);
        } else if (!e.empty && std::isfinite(e.hpl)) {
          hi = std::max(hi, e.hpl);
        }
      }
      if (row == 2) lo = 0, hi = std::max(hi, 1.5 * r.hal_m);
      if (row < 2) lo = std::max(lo, -4.5), hi = std::min(hi, 4.5);
      if (!(hi > lo)) lo = 0, hi = 1;
      auto Y = [&](double v) { return top + ph - ph * (std::clamp(v, lo, hi) - lo) / (hi - lo); };
      const char* what = row == 0 ? "x (m)" : row == 1 ? "y (m)" : "HPL (m)";
      add(o, "<text x=\"%.0f\" y=\"%.0f\">robot %d: %s</text>\n", left, top - 3, r.id, what);
      for (const auto& f : s.faults) {
        if (!concerns(f, r.id) || f.kind == "tag_survey" || f.kind == "clock_offset") continue;
        add(o, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.0f\" fill=\"%s\" opacity=\"0.6\"/>\n",
            X(f.start_s), top, std::max(1.0, X(f.end_s) - X(f.start_s)), ph, fault_colour(f.kind));
      }
      add(o, "<rect x=\"%.0f\" y=\"%.1f\" width=\"%.0f\" height=\"%.0f\" fill=\"none\" stroke=\"#444\"/>\n", left, top,
          W - left - right, ph);
      add(o, "<text x=\"%.0f\" y=\"%.1f\" text-anchor=\"end\">%.2f</text>\n", left - 4, top + 8, hi);
      add(o, "<text x=\"%.0f\" y=\"%.1f\" text-anchor=\"end\">%.2f</text>\n", left - 4, top + ph, lo);
      const double dt = r.epochs.size() > 1 ? 0.4 * (X(0.2) - X(0.0)) : 2.0;
      for (const auto& e : r.epochs) {
        const double ts = static_cast<double>(e.t_us - kFlightStartUs) * 1e-6;
        const double cx = X(ts);
        if (row < 2) {
          if (!e.empty)
            add(o, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\"/>\n", cx - dt,
                Y(e.h[row][1]), 2 * dt, std::max(0.5, Y(e.h[row][0]) - Y(e.h[row][1])),
                e.labelled > r.q ? "#e7b0b0" : "#a0a0a0");
          else
            add(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"red\"/>\n", cx, top, cx, top + ph);
        } else if (!e.empty) {
          add(o, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2\" fill=\"%s\"/>\n", cx, Y(e.hpl), e.flag ? "red" : "#2166ac");
        }
      }
      if (row < 2) {
        std::string pts;
        for (const auto& e : r.epochs)
          if (e.have_truth)
            add(pts, "%s%.1f,%.1f", pts.empty() ? "" : " ", X(static_cast<double>(e.t_us - kFlightStartUs) * 1e-6),
                Y(e.truth[row]));
        add(o, "<polyline points=\"%s\" fill=\"none\" stroke=\"black\" stroke-width=\"1.2\"/>\n", pts.c_str());
      } else if (std::isfinite(r.hal_m)) {
        add(o, "<line x1=\"%.0f\" y1=\"%.1f\" x2=\"%.0f\" y2=\"%.1f\" stroke=\"red\" stroke-dasharray=\"5,3\"/>\n",
            left, Y(r.hal_m), W - right, Y(r.hal_m));
        add(o, "<text x=\"%.0f\" y=\"%.1f\" text-anchor=\"end\" fill=\"red\">alert limit %.2f m</text>\n",
            W - right - 4, Y(r.hal_m) - 3, r.hal_m);
      }
    }
    y0 += rows * (ph + gap) + 20;
  }
  for (int k = 0; k <= static_cast<int>(t1); k += 2)
    add(o, "<text x=\"%.1f\" y=\"%.0f\" text-anchor=\"middle\">%d s</text>\n", X(k), y0, k);
  o += "</svg>\n";
  return o;
}

}  // namespace boundloc::flight
