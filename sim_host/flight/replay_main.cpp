// SPDX-License-Identifier: Apache-2.0
// boundloc-flight-replay: the main job on a flight recording. Frames -> AprilTag ->
// image-point intervals; serial bytes -> ptys -> drivers -> epoch assembler -> solver
// with the configured deadline; prints one JSON line per epoch (domains, estimates,
// timing, truth check), a summary, and writes the SVG figure.
//   boundloc-flight-replay REC.mcap [--svg OUT.svg] [--epochs FILE] [--quiet] [--no-deadline]
// (--help: the options). stdout is line-buffered, so `> log 2>&1` keeps lines whole.
// Exit: 0 ok and the truth inside every epoch's domain (or no truth recorded); 3 truth
// outside somewhere, or truth recorded but missing at some epoch's time; 2 bad input; 1 failure.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "boundloc/cli/cli.hpp"
#include "flight.hpp"

namespace {
double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(p / 100.0 * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}
}  // namespace

int main(int argc, char** argv) {
  boundloc::flight::ReplayOptions o;
  std::string path;
  CLI::App app{
      "The main job on a flight recording: frames -> AprilTag -> image-point intervals, serial bytes -> "
      "ptys -> drivers -> epoch assembler -> solver. Prints one JSON line per epoch on stdout, then a "
      "summary (on stderr, or on stdout with --quiet or --epochs).",
      "boundloc-flight-replay"};
  app.add_option("REC.mcap", path, "the flight recording (e.g. tests/data/flight/flight.mcap)")
      ->type_name("FILE")
      ->required();
  app.add_option("--svg", o.svg_path, "write the figure of the domains here")->type_name("OUT.svg");
  app.add_option("--epochs", o.epochs_path, "write the JSON lines to FILE instead of stdout")->type_name("FILE");
  app.add_flag("--quiet", o.quiet, "no JSON lines");
  app.add_option("--roi", o.roi,
                 "AprilTag only in the regions the last domain predicts: 1 on, 0 off "
                 "(default: the recording's roi_enabled)")
      ->check(CLI::Range(0, 1));
  bool no_deadline = false;
  app.add_flag("--no-deadline", no_deadline, "solve without the per-frame deadline");
  app.footer(
      "Exit status: 0 the truth inside every epoch's domain; 3 truth outside somewhere; 2 bad input; 1 failure.");
  if (const auto rc = boundloc::cli::parse(app, argc, argv)) return *rc;
  o.use_deadline = !no_deadline;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // whole JSON lines, also with 2>&1 into one file
  boundloc::flight::ReplaySummary s;
  std::string err;
  if (!boundloc::flight::replay_flight(path, o, s, err)) {
    std::fprintf(stderr, "boundloc-flight-replay: %s\n", err.c_str());
    return 2;
  }
  for (const std::string& w : s.warnings) std::fprintf(stderr, "boundloc-flight-replay: warning: %s\n", w.c_str());
  std::FILE* f = o.quiet || !o.epochs_path.empty() ? stdout : stderr;
  for (const auto& l : s.device_lines) std::fprintf(f, "%s\n", l.c_str());
  std::fprintf(f,
               "epochs %zu (frames %zu, bad frames %zu, with image points %zu), infeasible %zu, deadline reached %zu\n",
               s.epochs, s.frames, s.bad_frames, s.with_image, s.infeasible, s.deadline);
  for (const auto& r : s.robots)
    std::fprintf(f,
                 "robot %d: epochs %zu, truth checked %zu, truth outside %zu, empty %zu, mean hull width x %.3f m y "
                 "%.3f m yaw %.3f rad, "
                 "estimate error xy mean %.3f m max %.3f m\n",
                 r.id, r.epochs, r.checked, r.truth_outside, r.empty, r.mean_wx, r.mean_wy, r.mean_wyaw, r.mean_err_xy,
                 r.max_err_xy);
  std::fprintf(f,
               "latency per frame (ms): detection mean %.2f p50 %.2f p95 %.2f max %.2f; solving mean %.2f p50 %.2f p95 "
               "%.2f max %.2f; "
               "frame-to-domain mean %.2f p95 %.2f max %.2f\n",
               mean(s.detect_ms), pct(s.detect_ms, 50), pct(s.detect_ms, 95), pct(s.detect_ms, 100), mean(s.solve_ms),
               pct(s.solve_ms, 50), pct(s.solve_ms, 95), pct(s.solve_ms, 100), mean(s.total_ms), pct(s.total_ms, 95),
               pct(s.total_ms, 100));
  std::fprintf(f, "truth checked in %zu of %zu epochs (%zu truth samples)\n", s.epochs_checked, s.epochs,
               s.truth_samples);
  if (s.truth_outside == 0) std::fprintf(f, "truth inside the domain: all %zu epochs checked\n", s.epochs_checked);
  else std::fprintf(f, "TRUTH OUTSIDE THE DOMAIN: %zu of %zu epochs\n", s.truth_outside, s.epochs);
  if (!o.svg_path.empty()) std::fprintf(f, "figure: %s\n", o.svg_path.c_str());
  const bool unchecked = s.truth_samples > 0 && s.epochs_checked < s.epochs;
  if (unchecked) std::fprintf(f, "TRUTH MISSING AT %zu of %zu epochs\n", s.epochs - s.epochs_checked, s.epochs);
  return s.truth_outside == 0 && !unchecked ? 0 : 3;
}
