// SPDX-License-Identifier: Apache-2.0
// boundloc-team-replay: the main job on a team flight recording (team.hpp): one node per
// UAV, cooperative messages over a radio link model, and per robot: the truth inside every
// epoch whose labelled faults stay within q, availability, widths, faults named against the
// labels, protection levels, and the cooperation gain (each robot also without teammates).
//   boundloc-team-replay REC.mcap [--svg OUT.svg] [--epochs FILE] [--no-deadline]
//                        [--latency-ms L] [--jitter-ms J] [--loss P] [--link-seed S]
// Exit: 0 the truth inside every epoch the labels put within q; 3 not; 2 bad input; 1 failure.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "boundloc/cli/cli.hpp"
#include "team.hpp"

namespace {
double pct(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())) - 1));
  return v[i];
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}
}  // namespace

int main(int argc, char** argv) {
  namespace cli = boundloc::cli;
  namespace fl = boundloc::flight;
  fl::TeamOptions o;
  std::string path;
  CLI::App app{
      "The main job on a team flight recording: one node per UAV, cooperative messages over a radio link "
      "model, and the per-robot report.",
      "boundloc-team-replay"};
  app.add_option("REC.mcap", path, "the team flight recording (e.g. tests/data/flight/flight.mcap)")
      ->type_name("FILE")
      ->required();
  app.add_option("--svg", o.svg_path, "write the figure here")->type_name("OUT.svg");
  app.add_option("--epochs", o.epochs_path, "write one JSON line per robot and epoch here")->type_name("FILE");
  bool no_deadline = false;
  app.add_flag("--no-deadline", no_deadline, "solve without the per-frame deadline (deterministic)");
  cli::checked(app, "--latency-ms", o.latency_ms, "radio link latency, ms", "L", cli::real(0.0));
  cli::checked(app, "--jitter-ms", o.jitter_ms, "radio link jitter (uniform, added), ms", "J", cli::real(0.0));
  cli::checked(app, "--loss", o.loss, "radio link loss probability per message", "P", cli::real(0.0, 1.0));
  cli::checked(app, "--link-seed", o.link_seed, "seed of the link model", "S", cli::integer<std::uint32_t>(0));
  app.footer(
      "Exit status: 0 the truth inside every epoch whose labelled faults stay within q; 3 not; 2 bad input; 1 "
      "failure.");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  o.use_deadline = !no_deadline;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  fl::TeamSummary s;
  std::string err;
  if (!fl::replay_team(path, o, s, err)) {
    std::fprintf(stderr, "boundloc-team-replay: %s\n", err.c_str());
    return 2;
  }
  for (const std::string& w : s.warnings) std::printf("warning: %s\n", w.c_str());
  for (const auto& l : s.device_lines) std::printf("%s\n", l.c_str());
  std::printf("faults labelled in the recording: %zu\n", s.faults.size());
  for (const auto& f : s.faults)
    std::printf("  %-15s robot %d %-11s %d  %5.2f-%5.2f s  %.3g %s\n", f.kind.c_str(), f.robot, f.measurement.c_str(),
                f.other, f.start_s, f.end_s, f.magnitude, f.unit.c_str());
  std::printf(
      "radio link (latency %.0f ms + jitter %.0f ms, loss %.2f): %zu sent, %zu lost in labelled windows, %zu lost at "
      "random, %zu delivered through the receivers' radio ptys (%zu not whole), %zu decoded\n",
      o.latency_ms, o.jitter_ms, o.loss, s.link_sent, s.link_lost_window, s.link_lost_random, s.link_delivered,
      s.link_pty_errors, s.link_decoded);
  bool ok = true;
  for (const auto& r : s.robots) {
    std::size_t n = r.epochs.size(), avail = 0, within = 0, within_checked = 0, within_out = 0, over = 0, over_out = 0,
                flags = 0, named = 0, named_lab = 0, named_over = 0, alone_avail = 0;
    std::vector<double> wx, wy, hpl, awx, awy, cwx, cwy;
    std::string over_list;
    for (const auto& e : r.epochs) {
      if (!e.empty) {
        ++avail;
        wx.push_back(e.h[0][1] - e.h[0][0]);
        wy.push_back(e.h[1][1] - e.h[1][0]);
        hpl.push_back(e.hpl);
      }
      if (e.flag) ++flags;
      named += e.named, named_lab += e.named_labelled;
      if (e.over_q) named_over += e.named - e.named_labelled;
      if (!e.alone_empty) ++alone_avail;
      if (!e.empty && !e.alone_empty) {  // the gain: epochs where both have a domain
        cwx.push_back(e.h[0][1] - e.h[0][0]);
        cwy.push_back(e.h[1][1] - e.h[1][0]);
        awx.push_back(e.alone_h[0][1] - e.alone_h[0][0]);
        awy.push_back(e.alone_h[1][1] - e.alone_h[1][0]);
      }
      const double ts = static_cast<double>(e.t_us - fl::kFlightStartUs) * 1e-6;
      if (!e.over_q) {
        ++within;
        if (e.have_truth) {
          ++within_checked;
          if (!e.inside) {
            ++within_out;
            std::printf("  ROBOT %d TRUTH OUTSIDE at %.2f s (labelled bounds %zu <= q %u)%s\n", r.id, ts, e.labelled,
                        r.q, e.empty ? ", empty domain" : "");
          }
        }
      } else {
        ++over;
        if (e.have_truth && !e.inside) ++over_out;
        char b[48];
        std::snprintf(b, sizeof b, "%s%.1f(%zu)", over_list.empty() ? "" : " ", ts, e.labelled);  // (n): labelled
        over_list += b;
      }
    }
    ok &= within_out == 0;
    std::printf(
        "robot %d (q = %u): %zu epochs, truth inside in %zu of %zu checked epochs with at most q labelled "
        "bounds violated%s\n",
        r.id, r.q, n, within_checked - within_out, within_checked, within_out == 0 ? "" : "  <-- FAILED");
    std::printf("  epochs with more than q by the labels (or tracked on from one): %zu (truth outside in %zu)%s%s\n",
                over, over_out, over_list.empty() ? "" : ", at s (labelled bounds): ", over_list.c_str());
    std::printf(
        "  availability: %zu of %zu epochs with a domain (%.1f %%), integrity flag down (HPL <= %.2f m, VPL "
        "<= %.2f m) in %zu\n",
        avail, n, n ? 100.0 * static_cast<double>(avail) / static_cast<double>(n) : 0.0, r.hal_m, r.val_m, n - flags);
    std::printf("  hull width x mean %.3f m p95 %.3f m, y mean %.3f m p95 %.3f m; HPL mean %.3f m p95 %.3f m\n",
                mean(wx), pct(wx, 95), mean(wy), pct(wy, 95), mean(hpl), pct(hpl, 95));
    std::printf(
        "  outliers named by the solver (Result::outliers): %zu, covered by a label %zu, not covered %zu (%zu of "
        "them in epochs beyond q)\n",
        named, named_lab, named - named_lab, named_over);
    std::printf("  %s\n", r.assembler_line.c_str());
    if (!awx.empty())
      std::printf(
          "  cooperation gain (%zu epochs both with a domain; alone: %zu of %zu available): width x %.3f m "
          "with teammates vs %.3f m alone (p95 %.3f vs %.3f), y %.3f vs %.3f m (p95 %.3f vs %.3f)\n",
          cwx.size(), alone_avail, n, mean(cwx), mean(awx), pct(cwx, 95), pct(awx, 95), mean(cwy), mean(awy),
          pct(cwy, 95), pct(awy, 95));
  }
  if (!o.svg_path.empty()) {
    std::ofstream f(o.svg_path);
    f << fl::team_figure_svg(s);
    if (!f) {
      std::fprintf(stderr, "boundloc-team-replay: cannot write %s\n", o.svg_path.c_str());
      return 1;
    }
    std::printf("figure: %s\n", o.svg_path.c_str());
  }
  std::printf("%s\n", ok ? "truth inside every epoch whose labelled faults stay within q: yes"
                         : "TRUTH OUTSIDE IN AN EPOCH WHOSE LABELLED FAULTS STAY WITHIN q");
  return ok ? 0 : 3;
}
